//! Typed bulk data cards. Each struct's doc shows its Nastran field table; ids are still the
//! BDF ids (cross-referencing happens in `model`).

pub mod aero;
pub mod aero_requests;
pub mod control;
pub mod elements;
pub mod geometry;
pub mod loads;
pub mod monitors;
pub mod properties;

pub use aero::{
    Aefact, Aelist, Aero, AeroCards, Aeros, Aesurf, Caero1, Divisions, Paero1, Set1, Spline,
    SplineBoxes, SplineCard,
};
pub use aero_requests::{
    AeroRequestCards, Aestat, Delay, DloadCard, Flfact, Flutter, FlutterMethod, GustCard, Mkaero1,
    Tabled1, Tload1, Trim, TrimVariable,
};
pub use control::{Eigrl, Param, ParamValue};
pub use elements::{Beam, BeamCard, Conm2, OffsetFrame, Orientation, Rbar, Rbe2};
pub use geometry::{CoordKind, Cord1, Cord2, Grdset, Grid, GridBlanks};
pub use loads::{Grav, LoadCombination, NodalLoad, NodalLoadKind, Spc, SpcEntry};
pub use monitors::{Aecomp, ComponentList, Monpnt1};
pub use properties::{Mat1, PBar, PBeam, PShape, Section, ShapeStation, ShapeType, Station};
