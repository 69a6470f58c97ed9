//! Static optimisation and the maximal load a pose can withstand (Bishop et al. 2021,
//! "Simulation", eqs 5–7; docs/algorithms.md §A10 and §C).
//!
//! * [`problem`]: the static problem in plain matrices and its sign convention.
//! * [`static_opt`]: min Σ a^p + Σ (τ/F_opt)² subject to equilibrium, with infeasibility
//!   diagnosis.
//! * [`max_load`]: the maximal load factor as one LP, its duals, and the paper's bisection.
//! * [`speed`]: speed from the maximal vertical GRF through the BIRDS model (Bishop et al. 2018a).

pub mod max_load;
pub mod problem;
pub mod sensitivity;
pub mod speed;
pub mod static_opt;
pub mod strength;
pub mod study;

pub use problem::{ActivationBounds, OptimizeError, Reserve, Shortfall, StaticProblem};
