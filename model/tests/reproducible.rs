//! A run gives the same bits on every machine (`model/src/math.rs`): the elementary functions
//! come from the `libm` crate, not from the C library, which picks its `sin`, `cos` and `pow`
//! per processor. The SHA-256 of the reference gearbox's first 20 ms (the time histories, as
//! the service keeps it for every stored run in `data_sha256`) is pinned here, in the debug
//! test build; a release build gives the same value, and so does every x86-64 or aarch64
//! machine and operating system. The snapshot changes only with the model (and then the
//! solver counters in `tests/snapshots/` change with it); a machine on which it fails would
//! answer 410 for every evicted run it is asked to compute again.

use model::reference_config;

fn first_20_ms_sha256() -> String {
    let mut c = reference_config();
    c.simulation.duration_s = 0.02;
    c.simulation.discard_s = 0.0;
    let result = model::simulate(&c.validate().unwrap()).unwrap();
    result.time_histories.sha256()
}

#[test]
fn the_first_20_ms_of_the_reference_gearbox_hash_to_the_pinned_value() {
    insta::assert_snapshot!(first_20_ms_sha256());
}
