//! HTTP tests of `rattle serve`: the real server on port 0 with a temporary database (one
//! test binary, modules by subject).

mod connections;
mod hardening;
mod helpers;
mod jobs;
mod nvh;
mod openapi;
mod persistence;
mod requests;
mod results;
mod schema;
mod studies;
