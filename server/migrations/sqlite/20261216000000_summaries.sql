-- Light results (issue 10): the summary of a run, gzip-compressed JSON served as is. The
-- sampled data are Parquet files in the artifacts directory, a bounded cache: a run whose
-- files were evicted is computed again from its configuration (runs are deterministic;
-- `data_sha256` in the summary checks it). Results stored before this (`results.body`, one
-- JSON document) get a summary on first access and keep their body as the source of their
-- files. BLOB is BYTEA in PostgreSQL.
CREATE TABLE summaries (
    simulation_id TEXT PRIMARY KEY NOT NULL REFERENCES simulations (id) ON DELETE CASCADE,
    body BLOB NOT NULL,
    -- Size of the summary JSON and of the run's Parquet files, bytes.
    summary_bytes BIGINT NOT NULL,
    artifact_bytes BIGINT NOT NULL
);
