//! Uncertainty and sensitivity sweeps over a scene's declared parameters (`param`): sampling
//! designs (`design`: Monte Carlo, Latin hypercube, Saltelli, grid), the distributions the
//! parameters are drawn from (`distribution`), counter-based random numbers that make every
//! sample independent of threads and shards (`random`), summaries (`stats`) and Sobol
//! indices (`sobol`). The CLI's `paleomech sweep` runs the study per sample over these.

pub(crate) mod design;
pub(crate) mod distribution;
pub(crate) mod evaluate;
pub(crate) mod random;
pub(crate) mod run;
pub(crate) mod sobol;
pub(crate) mod stats;
pub(crate) mod table;

pub use distribution::*;
pub use evaluate::*;
pub use random::*;
pub use run::*;
pub use stats::*;
pub use table::*;

pub use design::{Design, Plan};
pub use distribution::Distribution;
pub use sobol::{SobolIndex, sobol_indices};
pub use stats::{Histogram, Summary, histogram, summarise};

use thiserror::Error;

/// What makes a sweep impossible to set up.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SweepError {
    /// A parameter's distribution is malformed.
    #[error("param \"{param}\": {reason}")]
    Distribution {
        /// The parameter.
        param: String,
        /// What is wrong.
        reason: String,
    },
    /// The design or its inputs are malformed.
    #[error("sweep design: {0}")]
    Design(String),
}
