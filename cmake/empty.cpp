// Keeps an OBJECT library valid while it has no sources of its own.
