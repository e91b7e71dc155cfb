//! Simulation jobs: the durable [`store`], and the [`worker`]s that take jobs from it and
//! run them on blocking threads.

pub mod migrations;
pub mod store;
pub mod studies;
pub mod worker;

pub use store::{Job, Status, Store};
pub use worker::Runner;

use sha2::{Digest, Sha256};

/// A new random job id: 128 bits from the operating system's generator, as 32 hex digits.
/// Ids double as share links, so they must not be guessable.
pub fn new_id() -> Result<String, getrandom::Error> {
    let mut bytes = [0u8; 16];
    getrandom::fill(&mut bytes)?;
    Ok(hex(&bytes))
}

/// Whether `id` looks like one of ours (saves a database query for garbage).
pub fn is_valid_id(id: &str) -> bool {
    id.len() == 32 && id.bytes().all(|b| matches!(b, b'0'..=b'9' | b'a'..=b'f'))
}

/// The hash that identifies a computation: the same configuration under the same model
/// version gives the same result, so it is computed once.
pub fn config_hash(model_version: &str, canonical_config: &str) -> String {
    let mut hasher = Sha256::new();
    hasher.update(model_version.as_bytes());
    hasher.update([0u8]);
    hasher.update(canonical_config.as_bytes());
    hex(&hasher.finalize())
}

fn hex(bytes: &[u8]) -> String {
    use std::fmt::Write;
    bytes
        .iter()
        .fold(String::with_capacity(2 * bytes.len()), |mut s, b| {
            let _ = write!(s, "{b:02x}");
            s
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_128_random_bits_in_hex() {
        let a = new_id().unwrap();
        let b = new_id().unwrap();
        assert!(is_valid_id(&a) && is_valid_id(&b));
        assert_ne!(a, b);
        assert!(!is_valid_id("../etc/passwd"));
    }

    #[test]
    fn hash_depends_on_version_and_config() {
        let h = config_hash("v1", "{}");
        assert_eq!(h.len(), 64);
        assert_eq!(h, config_hash("v1", "{}"));
        assert_ne!(h, config_hash("v2", "{}"));
        assert_ne!(h, config_hash("v1", "{ }"));
    }
}
