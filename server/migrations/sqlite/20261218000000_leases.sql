-- Issue 12: a claimed job carries its worker's id and a lease the worker renews (with its
-- progress, every second). A running job whose lease has expired goes back to whoever
-- claims next. The id stays after the run: it says which worker computed the result.
ALTER TABLE simulations ADD COLUMN worker_id TEXT;
ALTER TABLE simulations ADD COLUMN lease_until BIGINT;
