//! End-to-end tests of the rattle binary live in `tests/tests/`.
