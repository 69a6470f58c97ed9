//! Muscle physiology: maximal isometric force (Fmax) and the architecture it is estimated from.
//!
//! * `fmax` — eq. 2 of Bishop et al. (2021), the normalisations of eqs. 3–4, and the four
//!   strength variants of the *Coelophysis* study, each returning an [`fmax::FmaxEstimate`] with
//!   its provenance.
//! * [`alpha_shape`] — 2-D alpha shapes (Delaunay via `spade`) and the largest inscribed circle,
//!   used for the data-driven "average" (docs/algorithms.md §G).
//! * `extant` — reader of extant muscle-architecture CSV files (columns documented there).
//! * `published` — reader of the paper's Table 3 as shipped in `scenes/coelophysis/data/`.

pub(crate) mod alpha_shape;
pub(crate) mod extant;
pub(crate) mod fmax;
pub(crate) mod published;

pub use alpha_shape::*;
pub use extant::*;
pub use fmax::*;
pub use published::*;

pub use alpha_shape::{AlphaChoice, AlphaShape, AlphaShapeError, InscribedCircle};
pub use extant::{ExtantMuscle, TableError, points_by_homologue, read_extant_csv};
pub use fmax::{
    BodyWeight, DataDrivenAverage, FmaxError, FmaxEstimate, FunctionalGroup, MuscleTissue,
    NormalisedArchitecture, PaperStrengthVariant, Variant2Rule,
};
pub use published::{Table3Row, read_table3_csv};
