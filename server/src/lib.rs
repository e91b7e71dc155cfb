//! # The rattle HTTP service
//!
//! `rattle serve` puts the model behind a REST API: simulation jobs stored durably (sqlx,
//! SQLite by default, PostgreSQL to share them) before they are acknowledged, run by a
//! bounded set of workers on blocking threads (in the server, or in `rattle worker`
//! processes on other machines), results reachable by permanent, unguessable links.
//!
//! - [`settings`]: typed settings from flags and environment.
//! - [`alloc`]: the allocator setting that keeps the resident memory near what is in use.
//! - [`app`]: shared state, start-up and graceful shutdown.
//! - [`routes`]: one module per resource.
//! - [`jobs`]: the store, the queue and the workers.
//! - [`error`]: the one error type, answered as `application/problem+json`.
//! - [`openapi`]: the OpenAPI document.
//! - [`connections`]: the listener (timeouts, connection cap); [`edge`]: what every request
//!   must be (body type, size and time, URI length) and the page's headers and files.
//! - [`budget`]: the compute cost of a configuration, checked at submission.
//! - [`artifacts`]: the stored form of a run (summary, Parquet files) and reading it.
//! - [`audio`]: a channel rendered as a WAV file.

pub mod alloc;
pub mod app;
pub mod artifacts;
pub mod audio;
pub mod auth;
pub mod budget;
pub mod connections;
pub mod edge;
pub mod error;
pub mod gearbox_body;
pub mod jobs;
pub mod maps;
pub mod openapi;
pub mod routes;
pub mod settings;

pub use app::{App, AppState, RunningServer, StartError, serve, start};
pub use settings::{Settings, WorkerSettings};
