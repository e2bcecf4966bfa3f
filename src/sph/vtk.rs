//! Particle frames as legacy ASCII VTK POLYDATA in the shared format of docs/formats.md:
//! title `surfbreak sph frame t_s=<t> step=<n> dp_m=<dp> h_m=<h>`, POINTS `x 0 z`, VERTICES,
//! POINT_DATA with `kind` (0 fluid, 1 fixed, 2 moving), `id`, `density_kg_m3`, `pressure_pa`
//! and `VECTORS velocity_m_s` (`u 0 w`). Particles are written in id order.

use std::fmt::Write as _;
use std::path::Path;

use super::{ParticleKind, SphError, SphWorld};

/// The frame's text.
pub fn frame_text(w: &SphWorld) -> String {
    let eos = w.eos();
    // (kind, set, index) in id order
    let mut rows: Vec<(u32, ParticleKind, bool, usize)> =
        Vec::with_capacity(w.fluid.len() + w.bound.len());
    for i in 0..w.fluid.len() {
        rows.push((w.fluid.id[i], ParticleKind::Fluid, true, i));
    }
    for i in 0..w.bound.len() {
        let k = if w.bound.group[i] > 0 {
            ParticleKind::Moving
        } else {
            ParticleKind::Fixed
        };
        rows.push((w.bound.id[i], k, false, i));
    }
    rows.sort_by_key(|r| r.0);
    let n = rows.len();
    let mut s = String::with_capacity(n * 120);
    let _ = writeln!(s, "# vtk DataFile Version 3.0");
    let _ = writeln!(
        s,
        "surfbreak sph frame t_s={:e} step={} dp_m={:e} h_m={:e}",
        w.t_s, w.step, w.consts.dp, w.consts.h
    );
    let _ = writeln!(s, "ASCII\nDATASET POLYDATA\nPOINTS {n} double");
    let get = |fluid: bool| if fluid { &w.fluid } else { &w.bound };
    for &(_, _, fl, i) in &rows {
        let p = get(fl);
        let _ = writeln!(s, "{:e} 0 {:e}", p.x[i], p.z[i]);
    }
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for k in 0..n {
        let _ = writeln!(s, "1 {k}");
    }
    let _ = writeln!(
        s,
        "POINT_DATA {n}\nSCALARS kind int 1\nLOOKUP_TABLE default"
    );
    for r in &rows {
        let _ = writeln!(s, "{}", r.1 as i32);
    }
    let _ = writeln!(s, "SCALARS id int 1\nLOOKUP_TABLE default");
    for r in &rows {
        let _ = writeln!(s, "{}", r.0);
    }
    let _ = writeln!(s, "SCALARS density_kg_m3 double 1\nLOOKUP_TABLE default");
    for &(_, _, fl, i) in &rows {
        let _ = writeln!(s, "{:e}", get(fl).rho[i]);
    }
    let _ = writeln!(s, "SCALARS pressure_pa double 1\nLOOKUP_TABLE default");
    for &(_, _, fl, i) in &rows {
        let _ = writeln!(s, "{:e}", eos.pressure(get(fl).rho[i]));
    }
    let _ = writeln!(s, "VECTORS velocity_m_s double");
    for &(_, _, fl, i) in &rows {
        let p = get(fl);
        let _ = writeln!(s, "{:e} 0 {:e}", p.u[i], p.w[i]);
    }
    s
}

/// Write the frame to `path` atomically.
pub fn write_frame(path: &Path, w: &SphWorld) -> Result<(), SphError> {
    crate::output::write_atomic(path, frame_text(w).as_bytes())?;
    Ok(())
}
