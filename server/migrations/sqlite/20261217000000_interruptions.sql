-- Issue 15: a run cut short by the process dying (kill -9, a crash, the power) no longer
-- counts as an attempt; it is counted here instead. Only a generous number of them gives a
-- job up (a job that itself kills the process would otherwise restart it for ever).
ALTER TABLE simulations ADD COLUMN interruptions BIGINT NOT NULL DEFAULT 0;
