//! Building a solver from a method and its interpretation options: every
//! parameter checked (the sizes by [`super::limits`], their one owner; the
//! others here), the algorithm's parameters required and the ones it does
//! not use refused, so that a typo does not silently do nothing.

use super::cmaes::CmaEs;
use super::config::{Algorithm, MethodConfig};
use super::limits;
use super::options::{OptionName, SwarmOptions, Topology};
use super::random_search::RandomSearch;
use super::rules::Rule;
use super::solver::Solver;
use super::swarm::SwarmSolver;

/// What a [`ConfigError`] is about: a field of the method, or one of the
/// interpretation options it runs with (by its typed name: where a scenario
/// spells it is the scenario layer's business).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConfigField {
    /// A field of [`MethodConfig`] (`swarm`, `alpha`, ...).
    Method(&'static str),
    /// An interpretation option.
    Option(OptionName),
}

impl std::fmt::Display for ConfigField {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ConfigField::Method(name) => f.write_str(name),
            ConfigField::Option(o) => f.write_str(o.name()),
        }
    }
}

impl From<&'static str> for ConfigField {
    fn from(name: &'static str) -> Self {
        ConfigField::Method(name)
    }
}

impl From<OptionName> for ConfigField {
    fn from(o: OptionName) -> Self {
        ConfigField::Option(o)
    }
}

impl PartialEq<&str> for ConfigField {
    fn eq(&self, other: &&str) -> bool {
        let name = match self {
            ConfigField::Method(name) => name,
            ConfigField::Option(o) => o.name(),
        };
        name == *other
    }
}

/// A configuration error that names the field and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("method `{method}`, field `{field}`: {message}")]
pub struct ConfigError {
    /// The method label.
    pub method: String,
    /// The offending field.
    pub field: ConfigField,
    /// What was wrong and what is allowed.
    pub message: String,
}

/// A [`ConfigError`] about `field` of `method`.
pub fn err(
    method: &MethodConfig,
    field: impl Into<ConfigField>,
    message: impl Into<String>,
) -> ConfigError {
    ConfigError {
        method: method.name.clone(),
        field: field.into(),
        message: message.into(),
    }
}

/// How a refused float is shown: a NaN or an infinity is "not finite"
/// (never "missing": the value is there, it is just not a number to use).
pub fn got(x: f64) -> String {
    if x.is_finite() {
        format!("got {x}")
    } else {
        format!("got {x}, which is not finite")
    }
}

/// A required positive finite float.
fn need_f64(m: &MethodConfig, field: &'static str, v: Option<f64>) -> Result<f64, ConfigError> {
    match v {
        None => Err(err(
            m,
            field,
            format!(
                "required for algorithm {:?}; allowed: a finite number > 0 \
                 (MethodConfig::with_defaults fills Table 5's value)",
                m.algorithm
            ),
        )),
        Some(x) if x.is_finite() && x > 0.0 => Ok(x),
        Some(x) => Err(err(
            m,
            field,
            format!("{}; allowed: a finite number > 0", got(x)),
        )),
    }
}

fn need_usize(
    m: &MethodConfig,
    field: &'static str,
    v: Option<usize>,
) -> Result<usize, ConfigError> {
    match v {
        None => Err(err(
            m,
            field,
            format!(
                "required for algorithm {:?}; allowed: an integer >= 1 \
                 (MethodConfig::with_defaults fills Table 5's value)",
                m.algorithm
            ),
        )),
        // The range is the limits' (checked first).
        Some(x) => Ok(x),
    }
}

/// Parameters that the algorithm does not use are an error, so that a typo
/// such as `alpha` on canonical PSO does not silently do nothing.
fn forbid<T>(m: &MethodConfig, field: &'static str, v: &Option<T>) -> Result<(), ConfigError> {
    if v.is_some() {
        Err(err(
            m,
            field,
            format!("not used by algorithm {:?}; remove it", m.algorithm),
        ))
    } else {
        Ok(())
    }
}

/// Validate the options (things serde cannot check).
pub fn validate_options(method: &MethodConfig, o: &SwarmOptions) -> Result<(), ConfigError> {
    if !(o.bandwidth_h.is_finite() && o.bandwidth_h > 0.0) {
        return Err(err(
            method,
            OptionName::BandwidthH,
            format!("{}; allowed: a finite number > 0", got(o.bandwidth_h)),
        ));
    }
    if o.topology == Topology::Ring && o.ring_radius == 0 {
        return Err(err(
            method,
            OptionName::RingRadius,
            "got 0; allowed: an integer >= 1",
        ));
    }
    Ok(())
}

/// Build the solver a method describes.
pub fn build_solver(
    method: &MethodConfig,
    options: &SwarmOptions,
) -> Result<Box<dyn Solver>, ConfigError> {
    validate_options(method, options)?;
    // The sizes first, against their limits' one owner: a solver sized by
    // an absurd value would fail in an allocation, which aborts the process
    // (and a Python interpreter with it).
    limits::check_method(method).map_err(|(field, message)| err(method, field, message))?;
    if method.name.trim().is_empty() {
        return Err(err(method, "name", "empty; allowed: a non-empty label"));
    }
    let m = method;
    let total = options.total_asks(m.generations);
    let rule = match m.algorithm {
        Algorithm::Canonical | Algorithm::Variant2 => {
            let c1 = need_f64(m, "c1", m.c1)?;
            let c2 = need_f64(m, "c2", m.c2)?;
            forbid(m, "alpha", &m.alpha)?;
            forbid(m, "k", &m.k)?;
            forbid(m, "m", &m.m)?;
            forbid(m, "sigma0", &m.sigma0)?;
            if m.algorithm == Algorithm::Canonical {
                Rule::Canonical { c1, c2 }
            } else {
                Rule::Variant2 { c1, c2 }
            }
        }
        Algorithm::Variant1 => {
            let c1 = need_f64(m, "c1", m.c1)?;
            let c2 = need_f64(m, "c2", m.c2)?;
            let alpha = need_f64(m, "alpha", m.alpha)?;
            forbid(m, "k", &m.k)?;
            forbid(m, "m", &m.m)?;
            forbid(m, "sigma0", &m.sigma0)?;
            Rule::Variant1 { c1, c2, alpha }
        }
        Algorithm::Variant3 => {
            forbid(m, "c1", &m.c1)?;
            forbid(m, "c2", &m.c2)?;
            forbid(m, "alpha", &m.alpha)?;
            forbid(m, "k", &m.k)?;
            forbid(m, "m", &m.m)?;
            forbid(m, "sigma0", &m.sigma0)?;
            Rule::Variant3
        }
        Algorithm::Nepso => {
            forbid(m, "c1", &m.c1)?;
            forbid(m, "c2", &m.c2)?;
            forbid(m, "alpha", &m.alpha)?;
            forbid(m, "sigma0", &m.sigma0)?;
            let k = need_usize(m, "k", m.k)?;
            let cap = need_usize(m, "m", m.m)?;
            Rule::Nepso { k, m: cap }
        }
        Algorithm::Cmaes => {
            forbid(m, "c1", &m.c1)?;
            forbid(m, "c2", &m.c2)?;
            forbid(m, "alpha", &m.alpha)?;
            forbid(m, "k", &m.k)?;
            forbid(m, "m", &m.m)?;
            let sigma0 = match m.sigma0 {
                None => 0.3,
                Some(s) if s.is_finite() && s > 0.0 && s <= 1.0 => s,
                Some(s) => {
                    return Err(err(
                        m,
                        "sigma0",
                        format!("{}; allowed: a number in (0, 1]", got(s)),
                    ))
                }
            };
            return Ok(Box::new(CmaEs::new(m.swarm, total, sigma0)));
        }
        Algorithm::Random => {
            forbid(m, "c1", &m.c1)?;
            forbid(m, "c2", &m.c2)?;
            forbid(m, "alpha", &m.alpha)?;
            forbid(m, "k", &m.k)?;
            forbid(m, "m", &m.m)?;
            forbid(m, "sigma0", &m.sigma0)?;
            return Ok(Box::new(RandomSearch::new(m.swarm, total)));
        }
    };
    Ok(Box::new(SwarmSolver::new(
        rule,
        m.swarm,
        total,
        options.clone(),
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_validation_names_field() {
        let mut m = MethodConfig::table5(Algorithm::Variant1);
        m.alpha = None;
        let e = build_solver(&m, &SwarmOptions::default()).err().unwrap();
        assert_eq!(e.field, "alpha");
        assert_eq!(e.method, "PSO Variant 1");
        let mut m = MethodConfig::table5(Algorithm::Canonical);
        m.k = Some(3);
        assert_eq!(
            build_solver(&m, &SwarmOptions::default())
                .err()
                .unwrap()
                .field,
            "k"
        );
        let mut m = MethodConfig::table5(Algorithm::Nepso);
        m.m = Some(0);
        assert_eq!(
            build_solver(&m, &SwarmOptions::default())
                .err()
                .unwrap()
                .field,
            "m"
        );
        let mut m = MethodConfig::table5(Algorithm::Canonical);
        m.c1 = Some(f64::NAN);
        assert_eq!(
            build_solver(&m, &SwarmOptions::default())
                .err()
                .unwrap()
                .field,
            "c1"
        );
        let mut m = MethodConfig::table5(Algorithm::Canonical);
        m.swarm = 1;
        assert_eq!(
            build_solver(&m, &SwarmOptions::default())
                .err()
                .unwrap()
                .field,
            "swarm"
        );
        let o = SwarmOptions {
            bandwidth_h: 0.0,
            ..SwarmOptions::default()
        };
        let m = MethodConfig::table5(Algorithm::Nepso);
        assert_eq!(
            build_solver(&m, &o).err().unwrap().field,
            ConfigField::Option(OptionName::BandwidthH)
        );
        for a in Algorithm::ALL {
            assert!(build_solver(&MethodConfig::table5(a), &SwarmOptions::default()).is_ok());
        }
    }
}
