-- Simulation jobs and their results. Portable SQL (SQLite and PostgreSQL): TEXT ids,
-- BIGINT timestamps in milliseconds since the Unix epoch, DOUBLE PRECISION progress.
CREATE TABLE simulations (
    id TEXT PRIMARY KEY NOT NULL,
    -- queued | running | succeeded | failed | cancelled
    status TEXT NOT NULL,
    -- The validated configuration, JSON.
    config TEXT NOT NULL,
    -- SHA-256 of the model version and the canonical configuration JSON.
    config_hash TEXT NOT NULL,
    model_version TEXT NOT NULL,
    idempotency_key TEXT UNIQUE,
    progress DOUBLE PRECISION NOT NULL DEFAULT 0,
    error TEXT,
    -- How many times a worker started this job (a job that keeps killing the process is
    -- given up after a few).
    attempts INTEGER NOT NULL DEFAULT 0,
    created_at BIGINT NOT NULL,
    started_at BIGINT,
    finished_at BIGINT
);

CREATE INDEX simulations_status_created ON simulations (status, created_at);
CREATE INDEX simulations_hash ON simulations (config_hash, status);
CREATE INDEX simulations_created ON simulations (created_at);

-- The result JSON of a succeeded job, exactly as `rattle simulate` writes it.
CREATE TABLE results (
    simulation_id TEXT PRIMARY KEY NOT NULL REFERENCES simulations (id) ON DELETE CASCADE,
    body TEXT NOT NULL
);
