-- The schema of the SQLite migrations (../sqlite/, read them for the meaning of every
-- column) as it stands with issue 12, in PostgreSQL's types: BYTEA for BLOB, BIGINT for
-- every integer (the `Any` driver decodes them as i64).
CREATE TABLE simulations (
    id TEXT PRIMARY KEY NOT NULL,
    status TEXT NOT NULL,
    config TEXT NOT NULL,
    config_hash TEXT NOT NULL,
    model_version TEXT NOT NULL,
    idempotency_key TEXT UNIQUE,
    progress DOUBLE PRECISION NOT NULL DEFAULT 0,
    error TEXT,
    attempts BIGINT NOT NULL DEFAULT 0,
    created_at BIGINT NOT NULL,
    started_at BIGINT,
    finished_at BIGINT,
    interruptions BIGINT NOT NULL DEFAULT 0,
    worker_id TEXT,
    lease_until BIGINT
);

CREATE INDEX simulations_status_created ON simulations (status, created_at);
CREATE INDEX simulations_hash ON simulations (config_hash, status);
CREATE INDEX simulations_created ON simulations (created_at);

CREATE TABLE results (
    simulation_id TEXT PRIMARY KEY NOT NULL REFERENCES simulations (id) ON DELETE CASCADE,
    body TEXT NOT NULL
);

CREATE TABLE summaries (
    simulation_id TEXT PRIMARY KEY NOT NULL REFERENCES simulations (id) ON DELETE CASCADE,
    body BYTEA NOT NULL,
    summary_bytes BIGINT NOT NULL,
    artifact_bytes BIGINT NOT NULL
);

CREATE TABLE studies (
    id TEXT PRIMARY KEY NOT NULL,
    name TEXT NOT NULL,
    kind TEXT NOT NULL,
    spec TEXT NOT NULL,
    member_count BIGINT NOT NULL,
    margins TEXT NOT NULL,
    cancelled BIGINT NOT NULL DEFAULT 0,
    created_at BIGINT NOT NULL
);

CREATE TABLE study_members (
    study_id TEXT NOT NULL REFERENCES studies (id) ON DELETE CASCADE,
    idx BIGINT NOT NULL,
    parameters TEXT NOT NULL,
    simulation_id TEXT NOT NULL REFERENCES simulations (id),
    metrics TEXT,
    PRIMARY KEY (study_id, idx)
);

CREATE INDEX study_members_simulation ON study_members (simulation_id);
