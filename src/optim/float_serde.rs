//! Serde for floats that may be infinite. `serde_json` writes `inf` as
//! `null` and then refuses to read it back, but worst values
//! ([`Direction::worst`](super::Direction::worst)) are infinite by design, so
//! a checkpoint must spell them: finite numbers stay numbers, the others
//! become the strings `"inf"`, `"-inf"` (and `"nan"`, which solvers never
//! store).

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// One float in the extended spelling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ext(pub f64);

impl Serialize for Ext {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let v = self.0;
        if v.is_finite() {
            s.serialize_f64(v)
        } else if v.is_nan() {
            s.serialize_str("nan")
        } else if v > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Repr {
    Num(f64),
    Str(String),
}

impl<'de> Deserialize<'de> for Ext {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        match Repr::deserialize(d)? {
            Repr::Num(v) => Ok(Ext(v)),
            Repr::Str(s) => match s.as_str() {
                "inf" => Ok(Ext(f64::INFINITY)),
                "-inf" => Ok(Ext(f64::NEG_INFINITY)),
                "nan" => Ok(Ext(f64::NAN)),
                other => Err(serde::de::Error::custom(format!(
                    "expected a number, \"inf\", \"-inf\" or \"nan\", got \"{other}\""
                ))),
            },
        }
    }
}

/// `#[serde(with = "float_serde::scalar")]` for an `f64` field.
pub mod scalar {
    use super::Ext;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// Serialise one float.
    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        Ext(*v).serialize(s)
    }

    /// Deserialise one float.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ext::deserialize(d).map(|e| e.0)
    }
}

/// `#[serde(with = "float_serde::vec")]` for a `Vec<f64>` field.
pub mod vec {
    use super::Ext;
    use serde::{Deserialize, Deserializer, Serializer};

    /// Serialise a vector of floats.
    pub fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(v.iter().map(|x| Ext(*x)))
    }

    /// Deserialise a vector of floats.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Vec::<Ext>::deserialize(d).map(|v| v.into_iter().map(|e| e.0).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn infinities_round_trip_through_json() {
        for v in [1.5, -0.0, f64::INFINITY, f64::NEG_INFINITY, f64::MAX] {
            let s = serde_json::to_string(&Ext(v)).unwrap();
            let back: Ext = serde_json::from_str(&s).unwrap();
            assert_eq!(back.0.to_bits(), v.to_bits(), "{s}");
        }
        assert_eq!(
            serde_json::to_string(&Ext(f64::INFINITY)).unwrap(),
            "\"inf\""
        );
        assert!(serde_json::from_str::<Ext>("\"big\"").is_err());
    }
}
