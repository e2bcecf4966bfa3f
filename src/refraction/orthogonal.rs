//! Wave orthogonals: the ray through a point, traced seaward to the grid edge and shoreward to
//! the shoreline (BRIEF section 3).

use super::RefractionError;
use super::RefractionField;
use super::rays::{RayMedium, RayParams, trace_ray};

/// One point of an orthogonal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrthogonalPoint {
    /// Arc length from the seaward end, m (increasing shoreward).
    pub s_m: f64,
    /// x, m.
    pub x_m: f64,
    /// y, m.
    pub y_m: f64,
    /// Water depth, m.
    pub depth_m: f64,
}

/// A wave orthogonal (ray) through a point.
#[derive(Debug, Clone, PartialEq)]
pub struct Orthogonal {
    /// Points from the seaward end to the shoreline.
    pub points: Vec<OrthogonalPoint>,
    /// The point it was traced through.
    pub through: (f64, f64),
    /// Arc length of the point it was traced through, m.
    pub through_s_m: f64,
    /// Whether the seaward end is on the grid edge (false when it stopped on land or no-data).
    pub reaches_edge: bool,
}

impl Orthogonal {
    /// Total length, m.
    pub fn length_m(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.s_m)
    }

    /// CSV `s_m,x_m,y_m,depth_m` (CONTRACT.md).
    pub fn to_csv(&self) -> String {
        let mut s = String::from("s_m,x_m,y_m,depth_m\n");
        for p in &self.points {
            s.push_str(&format!("{},{},{},{}\n", p.s_m, p.x_m, p.y_m, p.depth_m));
        }
        s
    }

    /// A GeoJSON Feature with a LineString and `properties`.
    pub fn to_geojson(&self, properties: serde_json::Value) -> serde_json::Value {
        let coords: Vec<[f64; 2]> = self.points.iter().map(|p| [p.x_m, p.y_m]).collect();
        serde_json::json!({
            "type": "FeatureCollection",
            "features": [{
                "type": "Feature",
                "geometry": { "type": "LineString", "coordinates": coords },
                "properties": properties,
            }]
        })
    }
}

/// The orthogonal through (x, y): the ray through it in the field's wave direction, traced
/// backwards to the grid edge and forwards to the shoreline with RK4 (see [`super::rays`]).
///
/// Errors (bad input, field `--through`): the point is outside the grid, or on land, no-data or
/// a node the wave does not reach.
pub fn orthogonal_through(
    field: &RefractionField,
    medium: &RayMedium,
    x: f64,
    y: f64,
    params: &RayParams,
) -> Result<Orthogonal, RefractionError> {
    if !field.contains(x, y) {
        let s = field.spec;
        return Err(RefractionError::invalid(
            "--through",
            format!(
                "point ({x}, {y}) is outside the grid (x {} .. {}, y {} .. {})",
                s.x0_m,
                s.x0_m + (s.nx - 1) as f64 * s.dx_m,
                s.y0_m,
                s.y0_m + (s.ny - 1) as f64 * s.dy_m
            ),
        ));
    }
    let Some(fs) = field.sample(x, y) else {
        return Err(RefractionError::invalid(
            "--through",
            format!("point ({x}, {y}) is on land or no-data (or next to it): no wave there"),
        ));
    };
    if medium.sample(x, y).is_none() {
        return Err(RefractionError::invalid(
            "--through",
            format!("point ({x}, {y}) is in a cell with a dry node: no wave ray there"),
        ));
    }
    let th = fs.direction.1.atan2(fs.direction.0);
    let back = trace_ray(medium, x, y, th + std::f64::consts::PI, params);
    let fwd = trace_ray(medium, x, y, th, params);
    let back_len = back.points.last().map_or(0.0, |p| p.s_m);
    let mut points = Vec::with_capacity(back.points.len() + fwd.points.len());
    for p in back.points.iter().rev() {
        points.push((back_len - p.s_m, p.x_m, p.y_m));
    }
    for p in fwd.points.iter().skip(1) {
        points.push((back_len + p.s_m, p.x_m, p.y_m));
    }
    let points: Vec<OrthogonalPoint> = points
        .into_iter()
        .map(|(s, px, py)| OrthogonalPoint {
            s_m: s,
            x_m: px,
            y_m: py,
            depth_m: medium.depth(px, py).unwrap_or(f64::NAN),
        })
        .collect();
    if points.len() < 2 {
        return Err(RefractionError::failed(format!(
            "the orthogonal through ({x}, {y}) has no length"
        )));
    }
    Ok(Orthogonal {
        points,
        through: (x, y),
        through_s_m: back_len,
        reaches_edge: back.end == super::rays::RayEnd::LeftGrid,
    })
}
