//! Whole numbers of the JSON documents (a pair's teeth, a study's `count`, `samples` and
//! `seed`). JSON has one number type, and JSON Schema (so the service's OpenAPI document)
//! counts `13.0` as the integer 13; serde's integer types refuse it. These fields are read
//! with [`number`] (or [`option`] for an optional one), which take any JSON number without a
//! fraction inside the Rust type's range and refuse the rest (`13.5`, `-1`, `1e30`) with the
//! value and that range; the table's narrower ranges are validation's (`crate::validate`).
//!
//! ```ignore
//! #[serde(deserialize_with = "crate::whole::number")]
//! pub pinion_teeth: u32,
//! ```

use serde::de::{self, Deserialize, Deserializer, Visitor};
use std::fmt;
use std::marker::PhantomData;

/// An unsigned integer type a whole number is read into.
pub trait Unsigned: TryFrom<u64> {
    /// Its largest value.
    const MAX: u64;
}

impl Unsigned for u32 {
    const MAX: u64 = u32::MAX as u64;
}

impl Unsigned for u64 {
    const MAX: u64 = u64::MAX;
}

impl Unsigned for usize {
    const MAX: u64 = usize::MAX as u64;
}

/// Reads a whole number into `T` (`deserialize_with`).
pub fn number<'de, D: Deserializer<'de>, T: Unsigned>(deserializer: D) -> Result<T, D::Error> {
    Whole::deserialize(deserializer).map(|w: Whole<T>| w.0)
}

/// Reads an optional whole number into `T` (`deserialize_with`, with `default`): `null` is
/// `None`, as for a plain `Option`.
pub fn option<'de, D: Deserializer<'de>, T: Unsigned>(
    deserializer: D,
) -> Result<Option<T>, D::Error> {
    Option::<Whole<T>>::deserialize(deserializer).map(|w| w.map(|w| w.0))
}

/// A whole number of type `T`, read from any JSON number without a fraction.
struct Whole<T>(T);

impl<'de, T: Unsigned> Deserialize<'de> for Whole<T> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(WholeVisitor(PhantomData))
    }
}

struct WholeVisitor<T>(PhantomData<T>);

impl<T: Unsigned> WholeVisitor<T> {
    fn refuse<E: de::Error>(value: impl fmt::Display) -> E {
        E::custom(format!(
            "must be a whole number from 0 to {}, got {value}",
            T::MAX
        ))
    }
}

impl<T: Unsigned> Visitor<'_> for WholeVisitor<T> {
    type Value = Whole<T>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "a whole number from 0 to {}", T::MAX)
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Whole<T>, E> {
        T::try_from(v).map(Whole).map_err(|_| Self::refuse(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Whole<T>, E> {
        match u64::try_from(v) {
            Ok(v) => self.visit_u64(v),
            Err(_) => Err(Self::refuse(v)),
        }
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Whole<T>, E> {
        // 2^64: the first float above u64::MAX (which itself rounds to it as a float).
        const TWO_POW_64: f64 = 18_446_744_073_709_551_616.0;
        if v.is_finite() && v.fract() == 0.0 && (0.0..TWO_POW_64).contains(&v) {
            self.visit_u64(v as u64)
        } else {
            Err(Self::refuse(v))
        }
    }
}
