//! The breaking peak of a swell: the breaking node the wave reaches first.

use super::RefractionField;

/// The breaking peak of one swell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Row of the node.
    pub j: usize,
    /// Column of the node.
    pub i: usize,
    /// x, m.
    pub x_m: f64,
    /// y, m.
    pub y_m: f64,
    /// Depth, m.
    pub depth_m: f64,
    /// Wave height at breaking (capped at gamma h), m.
    pub wave_height_m: f64,
    /// Wave phase at the node, rad (smallest among breaking nodes).
    pub phase_rad: f64,
}

/// The breaking node with the smallest phase S (the first the wave reaches), ignoring nodes
/// within `field.params.peak_edge_margin` cells of the grid edge (where the boundary condition,
/// not the bathymetry, decides). `None` when no node breaks.
///
/// This is the study's "most seaward cell where H/h > 0.78" (BRIEF section 3) measured along
/// the wave's own travel rather than by distance from a chosen offshore line.
pub fn breaking_peak(field: &RefractionField) -> Option<Peak> {
    let (nx, ny) = (field.spec.nx, field.spec.ny);
    let m = field.params.peak_edge_margin;
    let mut best: Option<(f64, usize, usize)> = None;
    for j in m..ny.saturating_sub(m) {
        for i in m..nx.saturating_sub(m) {
            let s = field.phase_rad[(j, i)];
            if field.breaking[(j, i)] && s.is_finite() && best.is_none_or(|b| s < b.0) {
                best = Some((s, j, i));
            }
        }
    }
    best.map(|(s, j, i)| Peak {
        j,
        i,
        x_m: field.x(i),
        y_m: field.y(j),
        depth_m: field.depth_m[(j, i)],
        wave_height_m: field.wave_height_m[(j, i)],
        phase_rad: s,
    })
}
