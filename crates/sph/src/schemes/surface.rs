//! The node of the schemes written on the free surface (`sph`, `sph-hu`): the flux state
//! V_i = (H_i, H_i u_i), X̃_i = h_i/H_i, h_i and Z_i.

use crate::scheme::NodeInput;
use crate::space::Geometry;
use wbsph_real::Real;

/// What the pair loop of a free-surface scheme reads of one particle.
#[derive(Debug, Clone)]
pub struct SurfaceNode<T: Real, G: Geometry> {
    /// V_i = (H_i, u_i, H_i u_i) with what the flux needs of it once per particle.
    pub surface: G::State<T>,
    /// X̃_i = h_i/H_i.
    pub fraction: T,
    /// h_i.
    pub depth: T,
    /// Z_i.
    pub bottom: T,
}

impl<T: Real, G: Geometry> SurfaceNode<T, G> {
    /// A node to be overwritten.
    pub fn zero() -> Self {
        Self {
            surface: G::zero_state(),
            fraction: T::zero(),
            depth: T::zero(),
            bottom: T::zero(),
        }
    }

    /// Fills the node from h_i, q_i and Z_i: H_i = h_i + Z_i, u_i = q_i/h_i (0 where
    /// h_i = 0), X̃_i = h_i/H_i (`tmp` a temporary).
    #[inline(always)]
    pub fn prepare(&mut self, input: NodeInput<'_, T, G>, (g, zero): (&T, &T), tmp: &mut T) {
        let NodeInput {
            depth,
            discharge,
            bottom,
            ..
        } = input;
        G::set_state(&mut self.surface, (depth, discharge, bottom), (g, zero), tmp);
        self.fraction.assign_div(depth, G::state_depth(&self.surface));
        self.depth.clone_from(depth);
        self.bottom.clone_from(bottom);
    }
}
