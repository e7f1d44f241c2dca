// `tessera diff A B [options]`: two image files compared with the image-compare kit
// (tessera/imagecompare, docs/image-compare.md), in the style of OpenImageIO's idiff.
#pragma once

#include <string>
#include <vector>

/// Runs `tessera diff` with the arguments after the command name. Prints the report on stdout
/// (text, or one JSON object with --json) and returns the exit status: 0 the images agree, 3 they
/// do not (different sizes or channel counts included), 1 a file that cannot be read or written,
/// 2 bad arguments (with a message on stderr). Never throws.
int runDiff(const std::vector<std::string>& args);
