-- Issue 12: every process that runs jobs says so now and then (its id, how many simulations it
-- runs at once, when it was last seen), so that /healthz can count the workers of every
-- process sharing the database. A row not seen for a lease is a process that has gone.
CREATE TABLE workers (
    id TEXT PRIMARY KEY NOT NULL,
    threads BIGINT NOT NULL,
    seen_at BIGINT NOT NULL
);
