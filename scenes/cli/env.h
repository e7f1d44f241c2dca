// `tessera env convert|filter|sh|info`: the environment-map tool (in the style of cmft):
// conversions between the four mappings and the cube layouts, pre-filtering, spherical harmonics,
// and a report of what a file holds. docs/environment-maps.md has the conventions and examples.
#pragma once

#include <string>
#include <vector>

/// Runs `tessera env` with the arguments after "env". Exit status: 0 success, 1 a file that
/// cannot be read or written (outputs are written under temporary names and renamed into place
/// only once all of them are written), 2 bad arguments (with a message on
/// stderr). Never throws.
int runEnv(const std::vector<std::string>& args);
