# Cross-cutting and end-to-end tests; each owner adds a subdirectory.
