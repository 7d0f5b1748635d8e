//! Model -> [`Structure`]: the finite-element view of a model that the linear (modes, static)
//! and nonlinear (corotational) solvers share.
//!
//! * Rigid elements (RBE2, RBAR, RBAR1 with all six dependent components) are eliminated by the
//!   master-slave transformation: a dependent grid is carried by its (ultimate) independent grid
//!   through a rigid arm `r = X_dependent - X_master` (reference positions, basic). Beams, masses
//!   and loads at a dependent grid act on the master with that arm as an extra rigid offset, so
//!   the arm rotates with the master exactly in the nonlinear solver.
//! * DOFs: 6 per carrying grid, `[T1, T2, T3, R1, R2, R3]` in the grid's displacement (CD) frame;
//!   components fixed by SPC/SPC1 (the selected set) and GRID PS are removed. The numbering,
//!   frames and carriers are the structure's [`DofMap`] (gather, scatter, expand).
//! * Building it, in steps: carriers of the rigid elements, fixed components, the DOF numbering,
//!   the beams and the masses placed on their carrying grids.
//! * Units SI; matrices in N/m, kg; frames as in [`crate::model`].

use super::beam::MassKind;
use super::dof_map::Carrier;
use super::dof_map::DofMap;
use super::frame::BeamElement as FeBeam;
use super::pins::PinFlags;
use super::section::{BeamProperties, Material};
use super::{FeError, Mat12};
use crate::math::{Mat3, Vec3, skew};
use crate::model::loads::LoadCase;
use crate::model::{DofSet, GridId, Model, NodeIndex};

/// Errors of building or using the finite-element structure.
#[derive(Debug, thiserror::Error)]
pub enum StructureError {
    #[error("{card} {id}: {msg}")]
    Unsupported {
        card: &'static str,
        id: u32,
        msg: String,
    },
    #[error("{card} {id}")]
    Element {
        card: &'static str,
        id: u32,
        #[source]
        source: FeError,
    },
    #[error("grid {grid}: {msg}")]
    Grid { grid: u32, msg: String },
    #[error(transparent)]
    Model(#[from] crate::model::ModelError),
    #[error("the structure has no free degree of freedom left after the constraints")]
    NoFreeDofs,
}

/// A beam as the solvers see it: attached to carrying grids, offsets include rigid arms.
#[derive(Debug, Clone)]
pub struct PlacedBeam {
    /// Element id in the BDF.
    pub id: u32,
    /// Carrying grids of ends A and B.
    pub nodes: [NodeIndex; 2],
    /// Geometry, offsets (grid-to-end, incl. rigid arms), properties, pins.
    pub element: FeBeam,
}

/// A rigid mass attached to a carrying grid (kg, offset m basic, inertia kg m^2 basic about
/// the mass centre).
#[derive(Debug, Clone, Copy)]
pub struct PlacedMass {
    pub node: NodeIndex,
    pub offset: Vec3,
    pub mass: f64,
    pub inertia: Mat3,
}

/// Options for building a structure.
#[derive(Debug, Clone, Copy)]
pub struct StructureOptions {
    /// Constraint set (SPC/SPC1 id); `None`: only GRID PS constraints.
    pub spc_set: Option<u32>,
    pub mass: MassKind,
}

impl Default for StructureOptions {
    fn default() -> Self {
        StructureOptions {
            spc_set: None,
            mass: MassKind::Consistent,
        }
    }
}

/// One end's share of a beam's distributed mass (see [`Structure::beam_end_masses`]).
#[derive(Debug, Clone, Copy)]
pub struct BeamEndMass {
    /// Carrying node.
    pub node: NodeIndex,
    /// Offset [m] of the beam end from the carrying node's grid, basic.
    pub offset: Vec3,
    /// Mass [kg].
    pub mass: f64,
    /// Rotary inertia [kg m^2] about the end point, basic axes.
    pub inertia: Mat3,
}

/// The finite-element structure: DOF map, placed beams and masses.
#[derive(Debug, Clone)]
pub struct Structure<'m> {
    pub model: &'m Model,
    pub options: StructureOptions,
    /// Carriers, DOF frames and free DOF numbering of every grid.
    dofs: DofMap,
    pub beams: Vec<PlacedBeam>,
    pub masses: Vec<PlacedMass>,
    pub warnings: Vec<String>,
}

/// 6x6 mass matrix at a grid of a rigid mass with offset `c` and inertia `j` about its centre:
/// velocity of the centre `v = u' - skew(c) w`.
pub fn point_mass_matrix(mass: f64, c: &Vec3, j: &Mat3) -> nalgebra::Matrix6<f64> {
    let s = skew(c);
    let mut m = nalgebra::Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Mat3::identity() * mass));
    m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s * mass));
    m.fixed_view_mut::<3, 3>(3, 0).copy_from(&(s * mass));
    m.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(j - s * s * mass));
    m
}

/// Step 1: how every grid moves. A dependent grid of a rigid element is carried by its
/// (ultimate) independent grid, following chains of rigid elements, with the arm between their
/// reference positions; a closed loop or a grid dependent twice is refused.
fn rigid_carriers(model: &Model) -> Result<Vec<Carrier>, StructureError> {
    let n = model.grids.len();
    // Direct masters of dependent grids.
    let mut direct: Vec<Option<(NodeIndex, u32, &'static str)>> = vec![None; n];
    for link in &model.rigid {
        for &(d, comps) in &link.dependent {
            if comps != DofSet::ALL {
                return Err(StructureError::Unsupported {
                    card: link.card,
                    id: link.id,
                    msg: format!(
                        "grid {} depends in components {comps} only; flexrom's rigid elements need all six (123456)",
                        model.grids[d.0].id
                    ),
                });
            }
            if let Some((_, other, _)) = direct[d.0] {
                return Err(StructureError::Unsupported {
                    card: link.card,
                    id: link.id,
                    msg: format!(
                        "grid {} is already dependent in rigid element {other}",
                        model.grids[d.0].id
                    ),
                });
            }
            direct[d.0] = Some((link.independent, link.id, link.card));
        }
    }
    // Ultimate masters (chains of rigid elements), with cycle detection.
    let mut carrier = vec![Carrier::Own; n];
    for i in 0..n {
        let mut m = i;
        let mut steps = 0;
        while let Some((next, id, card)) = direct[m] {
            m = next.0;
            steps += 1;
            if steps > n {
                return Err(StructureError::Unsupported {
                    card,
                    id,
                    msg: "rigid elements form a closed loop".into(),
                });
            }
        }
        if m != i {
            carrier[i] = Carrier::Rigid {
                master: NodeIndex(m),
                arm: model.grids[i].x - model.grids[m].x,
            };
        }
    }
    Ok(carrier)
}

/// Step 2: the fixed components of every grid, GRID PS and the selected SPC/SPC1 set (zero
/// values only); a carried grid may not be constrained.
fn fixed_components(
    model: &Model,
    spc_set: Option<u32>,
    carrier: &[Carrier],
) -> Result<Vec<DofSet>, StructureError> {
    let n = model.grids.len();
    let mut fixed = vec![DofSet::NONE; n];
    for (i, g) in model.grids.iter().enumerate() {
        fixed[i] = fixed[i].union(g.ps);
    }
    if let Some(sid) = spc_set {
        for item in model.loads.spc_set(sid)? {
            if item.value != 0.0 {
                return Err(StructureError::Grid {
                    grid: model.grids[item.node.0].id.0,
                    msg: format!(
                        "SPC set {sid} enforces a displacement of {}: only zero values are supported",
                        item.value
                    ),
                });
            }
            fixed[item.node.0] = fixed[item.node.0].union(item.components);
        }
    }
    for i in 0..n {
        if !fixed[i].is_empty() && carrier[i] != Carrier::Own {
            return Err(StructureError::Grid {
                grid: model.grids[i].id.0,
                msg: "is constrained (SPC/PS) and also dependent on a rigid element; constrain its independent grid".into(),
            });
        }
    }
    Ok(fixed)
}

/// The element properties of a model beam property: its first and last stations as ends A and B.
fn element_properties(p: &crate::model::BeamProperty) -> BeamProperties {
    BeamProperties {
        end_a: p.stations[0].section,
        end_b: p.stations[p.stations.len() - 1].section,
        material: Material {
            e: p.material.e,
            g: p.material.g,
            rho: p.material.rho,
        },
        k1: p.k1,
        k2: p.k2,
    }
}

/// Step 4: the beams on their carrying grids, rigid arms added to the offsets, properties and
/// pins checked. A beam whose ends move with the same grid carries nothing and is left out
/// (with a warning).
fn place_beams(
    model: &Model,
    dofs: &DofMap,
    warnings: &mut Vec<String>,
) -> Result<Vec<PlacedBeam>, StructureError> {
    let mut beams = Vec::with_capacity(model.beams.len());
    for b in &model.beams {
        let card = b.kind.card_name();
        let (ma, arm_a) = dofs.carried(b.nodes[0]);
        let (mb, arm_b) = dofs.carried(b.nodes[1]);
        if ma == mb {
            warnings.push(format!("{card} {}: both ends move with grid {} through rigid elements; the beam carries no load and is left out", b.id, model.grids[ma.0].id));
            continue;
        }
        let p = &model.beam_properties[b.property];
        if p.stations.len() > 2 {
            warnings.push(format!(
                "{card} {}: property {} has {} stations; flexrom varies the section linearly from end A to end B",
                b.id,
                p.id,
                p.stations.len()
            ));
        }
        let element_error = |source| StructureError::Element {
            card,
            id: b.id,
            source,
        };
        let pins =
            PinFlags::from_nastran(b.pin_a.digits(), b.pin_b.digits()).map_err(element_error)?;
        let element = FeBeam {
            xa: model.grids[ma.0].x,
            xb: model.grids[mb.0].x,
            v: b.orientation,
            wa: arm_a + b.offset_a,
            wb: arm_b + b.offset_b,
            props: element_properties(p),
            pins,
        };
        element.props.validate().map_err(element_error)?;
        element.frame().map_err(element_error)?;
        beams.push(PlacedBeam {
            id: b.id,
            nodes: [ma, mb],
            element,
        });
    }
    Ok(beams)
}

/// Step 5: the point masses on their carrying grids, rigid arms added to the offsets.
fn place_masses(model: &Model, dofs: &DofMap) -> Vec<PlacedMass> {
    model
        .masses
        .iter()
        .map(|m| {
            let (node, arm) = dofs.carried(m.node);
            PlacedMass {
                node,
                offset: arm + m.offset,
                mass: m.mass,
                inertia: m.inertia,
            }
        })
        .collect()
}

impl<'m> Structure<'m> {
    /// Build the structure of `model` with the constraint set of `options`: carriers of the
    /// rigid elements, fixed components, the free DOF numbering (step 3, [`DofMap::new`]), then
    /// the beams and masses on their carrying grids.
    pub fn new(model: &'m Model, options: StructureOptions) -> Result<Self, StructureError> {
        let mut warnings = Vec::new();
        let carrier = rigid_carriers(model)?;
        let fixed = fixed_components(model, options.spc_set, &carrier)?;
        let frame: Vec<Mat3> = model.grids.iter().map(|g| g.cd_basis).collect();
        let dofs = DofMap::new(carrier, frame, &fixed);
        if dofs.n_free() == 0 {
            return Err(StructureError::NoFreeDofs);
        }
        let beams = place_beams(model, &dofs, &mut warnings)?;
        let masses = place_masses(model, &dofs);
        Ok(Structure {
            model,
            options,
            dofs,
            beams,
            masses,
            warnings,
        })
    }

    /// Carriers, DOF frames and free DOF numbering of every grid.
    #[inline]
    pub fn dofs(&self) -> &DofMap {
        &self.dofs
    }

    /// Number of free DOFs.
    #[inline]
    pub fn n_free(&self) -> usize {
        self.dofs.n_free()
    }

    /// Free DOF indices of the 12 element DOFs of a beam (None: fixed).
    pub fn element_dofs(&self, nodes: [NodeIndex; 2]) -> [Option<usize>; 12] {
        let mut out = [None; 12];
        for (e, n) in nodes.iter().enumerate() {
            out[6 * e..6 * e + 6].copy_from_slice(self.dofs.node_dofs(*n));
        }
        out
    }

    /// 12x12 transformation from DOF-frame components to basic components at two grids.
    pub fn frame_transform(&self, nodes: [NodeIndex; 2]) -> Mat12 {
        let mut t = Mat12::zeros();
        for (e, n) in nodes.iter().enumerate() {
            let q = self.dofs.frame(*n);
            t.fixed_view_mut::<3, 3>(6 * e, 6 * e).copy_from(q);
            t.fixed_view_mut::<3, 3>(6 * e + 3, 6 * e + 3).copy_from(q);
        }
        t
    }

    /// Grid (carrying or carried) by BDF id.
    pub fn node(&self, id: GridId) -> Option<NodeIndex> {
        self.model.node(id)
    }

    /// Carrying grid and arm of any grid.
    pub fn carried(&self, g: NodeIndex) -> (NodeIndex, Vec3) {
        self.dofs.carried(g)
    }

    /// The distributed beam mass lumped to the beam ends (as [`MassKind::Lumped`] does): for both ends of every
    /// beam, its carrying node, the end's offset, the mass and the polar (torsional) inertia about the element
    /// axis, `ip e e^T` with `ip = integral of rho (I1 + I2) N_end dx` (bending rotary inertia neglected, as in
    /// the beam mass matrices).
    pub fn beam_end_masses(&self) -> Vec<BeamEndMass> {
        let mut out = Vec::with_capacity(2 * self.beams.len());
        for b in &self.beams {
            let p = &b.element.props;
            let len = b.element.length();
            let (xa, xb) = b.element.ends();
            let axis = (xb - xa) / len;
            let axial = axis * axis.transpose();
            let q = crate::math::quadrature::gauss_legendre_unit(3);
            let (mut ma, mut mb, mut ia, mut ib) = (0.0, 0.0, 0.0, 0.0);
            for (s, w) in q {
                let m = p.mass_per_length_at(s) * len * w;
                let ip = p.polar_inertia_per_length_at(s) * len * w;
                ma += m * (1.0 - s);
                mb += m * s;
                ia += ip * (1.0 - s);
                ib += ip * s;
            }
            out.push(BeamEndMass {
                node: b.nodes[0],
                offset: b.element.wa,
                mass: ma,
                inertia: axial * ia,
            });
            out.push(BeamEndMass {
                node: b.nodes[1],
                offset: b.element.wb,
                mass: mb,
                inertia: axial * ib,
            });
        }
        out
    }

    /// Resultant force and moment (about the carrying grid, basic) per carrying grid of a load
    /// case in the reference configuration: nodal loads moved from carried grids through their
    /// arms, gravity on the point masses (at their centres) and on the lumped beam mass.
    pub fn reference_loads(&self, lc: &LoadCase) -> Vec<(NodeIndex, Vec3, Vec3)> {
        let mut out = Vec::new();
        for l in &lc.nodal {
            let (m, arm) = self.carried(l.node);
            out.push((m, l.force, l.moment + arm.cross(&l.force)));
        }
        if lc.gravity != Vec3::zeros() {
            for pm in &self.masses {
                let f = lc.gravity * pm.mass;
                out.push((pm.node, f, pm.offset.cross(&f)));
            }
            for e in self.beam_end_masses() {
                let f = lc.gravity * e.mass;
                out.push((e.node, f, e.offset.cross(&f)));
            }
        }
        out
    }
}
