-- Studies (issue 11): a study is a request (its spec JSON) and its members, each a
-- simulation job (an identical member reuses the job that computes or computed the same
-- configuration). The members' metrics are copied from their summaries on first read.
CREATE TABLE studies (
    id TEXT PRIMARY KEY NOT NULL,
    name TEXT NOT NULL,
    -- grid | monte_carlo
    kind TEXT NOT NULL,
    spec TEXT NOT NULL,
    member_count BIGINT NOT NULL,
    -- The rattle ratio of every gear of every member (JSON), computed at submission.
    margins TEXT NOT NULL,
    cancelled INTEGER NOT NULL DEFAULT 0,
    created_at BIGINT NOT NULL
);

CREATE TABLE study_members (
    study_id TEXT NOT NULL REFERENCES studies (id) ON DELETE CASCADE,
    idx BIGINT NOT NULL,
    -- Parameter path -> value (JSON).
    parameters TEXT NOT NULL,
    simulation_id TEXT NOT NULL REFERENCES simulations (id),
    -- The member's metrics (JSON), once its simulation has succeeded and been read.
    metrics TEXT,
    PRIMARY KEY (study_id, idx)
);

CREATE INDEX study_members_simulation ON study_members (simulation_id);
