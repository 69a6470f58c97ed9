//! Static optimisation and the maximal load a pose can withstand (Bishop et al. 2021,
//! "Simulation", eqs 5–7; docs/algorithms.md §A10 and §C).
//!
//! * `problem`: the static problem in plain matrices and its sign convention.
//! * `box_qp`: the exact solver of the p = 2 static optimisation (Goldfarb–Idnani dual active set).
//! * `static_opt`: min Σ a^p + Σ (τ/F_opt)² subject to equilibrium, with infeasibility
//!   diagnosis.
//! * [`max_load`]: the maximal load factor as one LP, its duals, and the paper's bisection.
//! * `speed`: speed from the maximal vertical GRF through the BIRDS model (Bishop et al. 2018a).

pub(crate) mod box_qp;
pub(crate) mod max_load;
pub(crate) mod problem;
pub(crate) mod results;
pub(crate) mod sensitivity;
pub(crate) mod speed;
pub(crate) mod static_opt;
pub(crate) mod strength;
pub(crate) mod study;

pub use max_load::*;
pub use sensitivity::*;
pub use speed::*;
pub use static_opt::*;
pub use strength::*;
pub use study::*;

pub use problem::{ActivationBounds, OptimizeError, Reserve, Shortfall, StaticProblem};
