//! Particles as structure-of-arrays (f64), one set for the fluid and one for the walls.

/// Kind of a particle as written to VTK frames (docs/formats.md shared format).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParticleKind {
    /// Fluid (0).
    Fluid = 0,
    /// Fixed boundary (1).
    Fixed = 1,
    /// Boundary moving on a prescribed path (2).
    Moving = 2,
}

/// A set of particles stored as structure-of-arrays. The order changes when the set is
/// reordered by cell; `id` is the stable identity.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParticleSet {
    /// Position x, m.
    pub x: Vec<f64>,
    /// Position z (up), m.
    pub z: Vec<f64>,
    /// Velocity u, m/s.
    pub u: Vec<f64>,
    /// Velocity w, m/s.
    pub w: Vec<f64>,
    /// Density, kg/m^3.
    pub rho: Vec<f64>,
    /// Stable ids.
    pub id: Vec<u32>,
    /// Boundary sets: position at t = 0 (the reference of the motion), m. Empty for fluid.
    pub x_ref: Vec<f64>,
    /// Boundary sets: reference z, m. Empty for fluid.
    pub z_ref: Vec<f64>,
    /// Boundary sets: unit normal into the fluid, x component (0 where none). Empty for fluid.
    pub nx: Vec<f64>,
    /// Boundary sets: unit normal into the fluid, z component. Empty for fluid.
    pub nz: Vec<f64>,
    /// Boundary sets: motion group (0 fixed, g > 0 moves with motion g-1). Empty for fluid.
    pub group: Vec<u32>,
    // --- integrator state and derivatives (same order as above) ---
    /// Position x at the start of the step, m.
    pub x0: Vec<f64>,
    /// Position z at the start of the step, m.
    pub z0: Vec<f64>,
    /// Velocity u at the start of the step, m/s.
    pub u0: Vec<f64>,
    /// Velocity w at the start of the step, m/s.
    pub w0: Vec<f64>,
    /// Density at the start of the step, kg/m^3.
    pub rho0: Vec<f64>,
    /// Last computed acceleration x, m/s^2.
    pub ax: Vec<f64>,
    /// Last computed acceleration z, m/s^2.
    pub az: Vec<f64>,
    /// Last computed density rate, kg/m^3/s.
    pub drho: Vec<f64>,
    /// Pressure from the EOS at the last evaluation, Pa.
    pub p: Vec<f64>,
    /// P / rho^2 at the last evaluation, m^5/(kg s^2) (the pressure term of BRIEF eq. 10).
    pub pt: Vec<f64>,
    /// Cell index from the last binning.
    pub cell: Vec<u32>,
}

impl ParticleSet {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Add a fluid particle.
    pub fn push_fluid(&mut self, id: u32, x: f64, z: f64, u: f64, w: f64, rho: f64) {
        self.x.push(x);
        self.z.push(z);
        self.u.push(u);
        self.w.push(w);
        self.rho.push(rho);
        self.id.push(id);
    }

    /// Add a boundary particle at rest at (x, z) with inward normal n and motion group.
    #[allow(clippy::too_many_arguments)]
    pub fn push_boundary(&mut self, id: u32, x: f64, z: f64, rho: f64, n: [f64; 2], group: u32) {
        self.push_fluid(id, x, z, 0.0, 0.0, rho);
        self.x_ref.push(x);
        self.z_ref.push(z);
        self.nx.push(n[0]);
        self.nz.push(n[1]);
        self.group.push(group);
    }

    /// Size the work arrays to the particle count (no allocation later in the step).
    pub fn finish(&mut self) {
        let n = self.len();
        for v in [
            &mut self.x0,
            &mut self.z0,
            &mut self.u0,
            &mut self.w0,
            &mut self.rho0,
            &mut self.ax,
            &mut self.az,
            &mut self.drho,
            &mut self.p,
            &mut self.pt,
        ] {
            v.resize(n, 0.0);
        }
        self.cell.resize(n, 0);
    }

    /// Copy the state into the start-of-step arrays.
    pub fn save_state(&mut self) {
        self.x0.copy_from_slice(&self.x);
        self.z0.copy_from_slice(&self.z);
        self.u0.copy_from_slice(&self.u);
        self.w0.copy_from_slice(&self.w);
        self.rho0.copy_from_slice(&self.rho);
    }

    /// Restore the state from the start-of-step arrays (the last good state).
    pub fn restore_state(&mut self) {
        self.x.copy_from_slice(&self.x0);
        self.z.copy_from_slice(&self.z0);
        self.u.copy_from_slice(&self.u0);
        self.w.copy_from_slice(&self.w0);
        self.rho.copy_from_slice(&self.rho0);
    }

    /// Apply the permutation `perm` (new index -> old index) to the state, the derivatives and
    /// the ids, using `tmp_f` and `tmp_u` as scratch. The start-of-step copies and the
    /// pressures are not permuted: the step rewrites them after sorting.
    pub fn permute(&mut self, perm: &[u32], tmp_f: &mut Vec<f64>, tmp_u: &mut Vec<u32>) {
        fn apply<T: Copy>(v: &mut Vec<T>, perm: &[u32], tmp: &mut Vec<T>) {
            if v.is_empty() {
                return;
            }
            tmp.clear();
            tmp.extend(perm.iter().map(|&i| v[i as usize]));
            std::mem::swap(v, tmp);
        }
        for v in [
            &mut self.x,
            &mut self.z,
            &mut self.u,
            &mut self.w,
            &mut self.rho,
            &mut self.x_ref,
            &mut self.z_ref,
            &mut self.nx,
            &mut self.nz,
            &mut self.ax,
            &mut self.az,
            &mut self.drho,
        ] {
            apply(v, perm, tmp_f);
        }
        for v in [&mut self.id, &mut self.group, &mut self.cell] {
            apply(v, perm, tmp_u);
        }
    }

    /// The state of particle `i` for reports.
    pub fn state(&self, i: usize, fluid: bool) -> super::ParticleState {
        super::ParticleState {
            id: self.id[i],
            fluid,
            x_m: self.x[i],
            z_m: self.z[i],
            u_m_s: self.u[i],
            w_m_s: self.w[i],
            rho_kg_m3: self.rho[i],
        }
    }
}
