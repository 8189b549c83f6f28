//! Fixtures the integration tests share (`crate::support::...`); the
//! benches include single files of them with `#[path]`.

#[cfg(feature = "cli")]
pub mod bin;
#[cfg(feature = "cli")]
pub mod disk;
#[cfg(feature = "cli")]
pub mod folders;
#[cfg(feature = "biped")]
pub mod ode_abort;
#[cfg(feature = "biped")]
pub mod scenes;
#[cfg(feature = "cli")]
pub mod sphere;
#[cfg(feature = "cli")]
pub mod tiny;
