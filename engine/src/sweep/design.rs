//! Sampling designs of a sweep over k parameters. Every design is row-addressable: the inputs of
//! row r are a pure function of (design, seed, r), so a shard computes only its own rows and a
//! sharded sweep equals the unsharded one bit for bit.
//!
//! * `mc`: independent uniforms, mapped through each parameter's quantile function.
//! * `lhs`: Latin hypercube (McKay, Beckman & Conover 1979): each parameter's range is cut into
//!   N equiprobable strata, a seeded random permutation assigns one stratum per row, and the point
//!   is uniform inside it.
//! * `sobol`: Saltelli's scheme for Sobol indices (Saltelli et al. 2010, Comput. Phys. Commun.
//!   181:259): two independent N × k matrices A and B, and for each parameter j the matrix A_B^(j)
//!   (A with column j from B); N(k + 2) rows, grouped per base row i as A_i, B_i, A_B^(1)_i, …,
//!   A_B^(k)_i. A and B are pseudo-random here, not a quasi-random Sobol sequence (the estimators
//!   are the same; convergence is O(N^-1/2)).
//! * `grid`: a full factorial grid with n_j levels spaced evenly over [lo_j, hi_j] (ends
//!   included), the last parameter varying fastest.

use super::SweepError;
use super::random::{below, uniform};

/// A sampling design.
#[derive(Debug, Clone, PartialEq)]
pub enum Design {
    /// Monte Carlo.
    MonteCarlo,
    /// Latin hypercube.
    LatinHypercube,
    /// Saltelli's A, B, A_B^(j) scheme for Sobol indices.
    Saltelli,
    /// Full factorial grid, levels per parameter (each ≥ 2).
    Grid(Vec<usize>),
}

impl Design {
    /// The design named `name` ("mc", "lhs", "sobol"; "grid" takes `levels`).
    pub fn parse(name: &str, levels: Option<Vec<usize>>) -> Result<Design, SweepError> {
        match (name, levels) {
            ("mc", None) => Ok(Design::MonteCarlo),
            ("lhs", None) => Ok(Design::LatinHypercube),
            ("sobol", None) => Ok(Design::Saltelli),
            ("grid", Some(l)) => {
                if l.iter().any(|&n| n < 2) {
                    return Err(SweepError::Design(
                        "every grid parameter needs at least 2 levels".into(),
                    ));
                }
                Ok(Design::Grid(l))
            }
            ("grid", None) => Err(SweepError::Design(
                "the grid design needs --grid name=lo:hi:n,… (or name=n)".into(),
            )),
            (other, Some(_)) if other != "grid" => {
                Err(SweepError::Design("--grid goes with --design grid".into()))
            }
            (other, _) => Err(SweepError::Design(format!(
                "unknown design \"{other}\"; use mc, lhs, sobol or grid"
            ))),
        }
    }

    /// Its name as on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Design::MonteCarlo => "mc",
            Design::LatinHypercube => "lhs",
            Design::Saltelli => "sobol",
            Design::Grid(_) => "grid",
        }
    }
}

/// A design laid out for `k` parameters: the number of rows and each row's point in the unit
/// cube. For `mc`, `lhs` and `sobol` the point is a vector of probabilities (map each through the
/// parameter's quantile function); for `grid` it is the fraction of the way from lo to hi.
#[derive(Debug, Clone)]
pub struct Plan {
    design: Design,
    seed: u64,
    k: usize,
    /// `samples`: rows for mc / lhs, base rows N for sobol; ignored for grid.
    n: usize,
    /// Latin hypercube strata: `strata[j][i]` is row i's stratum of parameter j.
    strata: Vec<Vec<usize>>,
}

impl Plan {
    /// Lays out `design` for `k` parameters with `samples` (mc, lhs: rows; sobol: base rows N)
    /// and `seed`. Errors for k = 0, samples = 0, or a grid whose level count differs from k.
    pub fn new(design: Design, k: usize, samples: usize, seed: u64) -> Result<Plan, SweepError> {
        if k == 0 {
            return Err(SweepError::Design("no parameter to vary".into()));
        }
        if let Design::Grid(levels) = &design {
            if levels.len() != k {
                return Err(SweepError::Design(format!(
                    "the grid has {} parameters, the sweep varies {k}",
                    levels.len()
                )));
            }
        } else if samples == 0 {
            return Err(SweepError::Design("--samples must be ≥ 1".into()));
        }
        let strata = if design == Design::LatinHypercube {
            (0..k)
                .map(|j| {
                    // Fisher–Yates on 0..n, seeded per parameter (stream 2k + j).
                    let mut p: Vec<usize> = (0..samples).collect();
                    for i in (1..samples).rev() {
                        let r = below(seed, (2 * k + j) as u64, i as u64, (i + 1) as u64) as usize;
                        p.swap(i, r);
                    }
                    p
                })
                .collect()
        } else {
            Vec::new()
        };
        Ok(Plan {
            design,
            seed,
            k,
            n: samples,
            strata,
        })
    }

    /// The design.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// Number of rows (model evaluations).
    pub fn rows(&self) -> usize {
        match &self.design {
            Design::MonteCarlo | Design::LatinHypercube => self.n,
            Design::Saltelli => self.n * (self.k + 2),
            Design::Grid(levels) => levels.iter().product(),
        }
    }

    /// Base rows N of a Saltelli design (rows / (k + 2)); the row count otherwise.
    pub fn base_rows(&self) -> usize {
        match self.design {
            Design::Saltelli => self.n,
            _ => self.rows(),
        }
    }

    /// Whether row points are probabilities (true) or grid fractions (false).
    pub fn probabilities(&self) -> bool {
        !matches!(self.design, Design::Grid(_))
    }

    /// The unit-cube point of row `row` (< [`Plan::rows`]).
    pub fn point(&self, row: usize) -> Vec<f64> {
        let (seed, k) = (self.seed, self.k);
        let a = |i: usize, j: usize| uniform(seed, j as u64, i as u64);
        let b = |i: usize, j: usize| uniform(seed, (k + j) as u64, i as u64);
        match &self.design {
            Design::MonteCarlo => (0..k).map(|j| a(row, j)).collect(),
            Design::LatinHypercube => (0..k)
                .map(|j| (self.strata[j][row] as f64 + b(row, j)) / self.n as f64)
                .collect(),
            Design::Saltelli => {
                let (i, m) = (row / (k + 2), row % (k + 2));
                (0..k)
                    .map(|j| match m {
                        0 => a(i, j),
                        1 => b(i, j),
                        _ if j == m - 2 => b(i, j),
                        _ => a(i, j),
                    })
                    .collect()
            }
            Design::Grid(levels) => {
                let mut rest = row;
                let mut out = vec![0.0; k];
                for j in (0..k).rev() {
                    let d = rest % levels[j];
                    rest /= levels[j];
                    out[j] = d as f64 / (levels[j] - 1) as f64;
                }
                out
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latin_hypercube_puts_one_point_in_every_stratum() {
        let p = Plan::new(Design::LatinHypercube, 3, 50, 9).unwrap();
        for j in 0..3 {
            let mut seen = [false; 50];
            for r in 0..50 {
                let u = p.point(r)[j];
                seen[(u * 50.0) as usize] = true;
            }
            assert!(seen.iter().all(|s| *s), "parameter {j}");
        }
    }

    #[test]
    fn saltelli_rows_mix_a_and_b_column_by_column() {
        let p = Plan::new(Design::Saltelli, 3, 4, 1).unwrap();
        assert_eq!(p.rows(), 20);
        for i in 0..4 {
            let (a, b) = (p.point(5 * i), p.point(5 * i + 1));
            for j in 0..3 {
                let ab = p.point(5 * i + 2 + j);
                for c in 0..3 {
                    assert_eq!(ab[c], if c == j { b[c] } else { a[c] });
                }
            }
        }
    }

    #[test]
    fn grid_covers_the_ends_last_parameter_fastest() {
        let p = Plan::new(Design::Grid(vec![2, 3]), 2, 0, 0).unwrap();
        let pts: Vec<Vec<f64>> = (0..p.rows()).map(|r| p.point(r)).collect();
        assert_eq!(pts[0], [0.0, 0.0]);
        assert_eq!(pts[1], [0.0, 0.5]);
        assert_eq!(pts[5], [1.0, 1.0]);
        assert!(!p.probabilities());
    }

    #[test]
    fn bad_designs_are_refused() {
        assert!(Design::parse("halton", None).is_err());
        assert!(Design::parse("grid", None).is_err());
        assert!(Design::parse("grid", Some(vec![1])).is_err());
        assert!(Plan::new(Design::MonteCarlo, 0, 10, 0).is_err());
        assert!(Plan::new(Design::MonteCarlo, 2, 0, 0).is_err());
        assert!(Plan::new(Design::Grid(vec![2]), 2, 0, 0).is_err());
    }
}
