//! The tests of single modules of the model (spectra, maps, levels, orders, the resampler,
//! the eigen-solver, the metrics, the DOP853 tableau, ...), through the crate's public API:
//! one file here per module of `model/src`. They were unit tests inside the modules; as one
//! integration test the model's library is compiled once for the test build instead of
//! twice (`[lib] test = false` in `model/Cargo.toml`; `docs/performance.md`, "Test time").

mod analysis;
mod dop853;
mod eigen;
mod envelope;
mod levels;
mod math;
mod metrics;
mod orders;
mod ranges;
mod resample;
mod spectrum;
mod timefreq;
mod whole;

/// The library is not compiled for its own tests (`[lib] test = false`), so a unit test
/// written inside `model/src` would never run: each belongs in a file here.
#[test]
fn no_test_is_written_inside_the_library() {
    fn rust_files(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("model/src is readable") {
            let path = entry.expect("a directory entry").path();
            if path.is_dir() {
                rust_files(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    let mut files = Vec::new();
    rust_files(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src"),
        &mut files,
    );
    assert!(files.len() > 20, "found {} files", files.len());
    for file in files {
        let text = std::fs::read_to_string(&file).unwrap();
        for marker in ["#[cfg(test)]", "#[test]"] {
            assert!(
                !text.contains(marker),
                "{} has {marker}: the library's tests never run (model/Cargo.toml); put the \
                 test in model/tests/modules",
                file.display()
            );
        }
    }
}
