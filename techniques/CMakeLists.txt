# techniques/: the course's techniques as functors (later issues).
