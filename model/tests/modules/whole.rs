//! The tests of `model::whole`.

use model::whole::*;

#[derive(Debug, serde::Deserialize)]
struct Teeth {
    #[serde(deserialize_with = "number")]
    n: u32,
    #[serde(default, deserialize_with = "option")]
    count: Option<usize>,
}

fn read(json: &str) -> Result<Teeth, String> {
    serde_json::from_str(json).map_err(|e| e.to_string())
}

#[test]
fn a_whole_number_with_a_zero_fraction_is_read() {
    let t = read(r#"{"n": 13.0, "count": 4e0}"#).unwrap();
    assert_eq!((t.n, t.count), (13, Some(4)));
    assert_eq!(read(r#"{"n": 13}"#).unwrap().n, 13);
    assert_eq!(read(r#"{"n": 0, "count": null}"#).unwrap().count, None);
    assert_eq!(read(r#"{"n": 4294967295.0}"#).unwrap().n, u32::MAX);
}

#[test]
fn a_fraction_a_negative_or_too_large_a_number_is_refused_with_its_value() {
    for (json, got) in [
        (r#"{"n": 13.5}"#, "got 13.5"),
        (r#"{"n": -1}"#, "got -1"),
        (r#"{"n": -2.0}"#, "got -2"),
        (r#"{"n": 4294967296}"#, "got 4294967296"),
        (r#"{"n": 1e30}"#, "got 1000000000000000000000000000000"),
        (r#"{"n": 1, "count": 0.25}"#, "got 0.25"),
    ] {
        let err = read(json).unwrap_err();
        assert!(
            err.contains("must be a whole number from 0 to"),
            "{json}: {err}"
        );
        assert!(err.contains(got), "{json}: {err}");
    }
    let err = read(r#"{"n": "13"}"#).unwrap_err();
    assert!(
        err.contains("expected a whole number from 0 to 4294967295"),
        "{err}"
    );
}

#[test]
fn the_largest_u64_is_read_and_two_to_the_64_is_not() {
    #[derive(serde::Deserialize)]
    struct Seed {
        #[serde(deserialize_with = "number")]
        seed: u64,
    }
    let seed = |json: &str| serde_json::from_str::<Seed>(json).map(|s| s.seed);
    assert_eq!(seed(r#"{"seed": 18446744073709551615}"#).unwrap(), u64::MAX);
    assert!(seed(r#"{"seed": 18446744073709551616.0}"#).is_err());
    assert_eq!(seed(r#"{"seed": 9007199254740992.0}"#).unwrap(), 1 << 53);
}
