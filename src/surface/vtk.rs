//! Reader for the SPH particle frames (legacy ASCII VTK, `DATASET POLYDATA`), exactly the format
//! the SPH stage writes: title line
//! `surfbreak sph frame t_s=<time> step=<n> dp_m=<spacing> h_m=<smoothing length>`, POINTS
//! `x 0 z`, `VERTICES N 2N`, then `POINT_DATA N` with `SCALARS kind int 1` (0 fluid, 1 fixed
//! boundary, 2 moving boundary), `SCALARS id int 1`, `SCALARS density_kg_m3 double 1`,
//! `SCALARS pressure_pa double 1` (each with `LOOKUP_TABLE default`) and
//! `VECTORS velocity_m_s double`. Only the positions and `kind` are needed here; the other
//! arrays are read past (any other SCALARS/VECTORS arrays too).

use std::path::{Path, PathBuf};

use super::SurfaceError;

/// Particle kind: fluid.
pub const KIND_FLUID: i32 = 0;

/// One particle frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ParticleFrame {
    /// Simulated time, s (title `t_s=`).
    pub t_s: f64,
    /// Time step number (title `step=`), 0 when absent.
    pub step: u64,
    /// Initial particle spacing, m (title `dp_m=`).
    pub dp_m: f64,
    /// Smoothing length, m (title `h_m=`), `NaN` when absent.
    pub h_m: f64,
    /// Particle positions `(x, z)`, m.
    pub positions: Vec<[f64; 2]>,
    /// Particle kinds (0 fluid, 1 fixed boundary, 2 moving boundary).
    pub kind: Vec<i32>,
}

impl ParticleFrame {
    /// Positions of the fluid particles (kind 0).
    pub fn fluid(&self) -> Vec<[f64; 2]> {
        self.select(|k| k == KIND_FLUID)
    }

    /// Positions of the boundary particles (kind 1 and 2).
    pub fn boundary(&self) -> Vec<[f64; 2]> {
        self.select(|k| k != KIND_FLUID)
    }

    fn select(&self, f: impl Fn(i32) -> bool) -> Vec<[f64; 2]> {
        self.positions
            .iter()
            .zip(&self.kind)
            .filter(|(_, k)| f(**k))
            .map(|(p, _)| *p)
            .collect()
    }
}

/// The frame files `DIR/frames/frame_NNNNN.vtk` of a run, sorted by frame number, with their
/// numbers. An error (bad input) when there is no such directory or no frame in it.
pub fn list_frames(run_dir: &Path) -> Result<Vec<(u32, PathBuf)>, SurfaceError> {
    let dir = run_dir.join("frames");
    let rd = std::fs::read_dir(&dir).map_err(|e| SurfaceError::InvalidInput {
        field: dir.display().to_string(),
        message: format!("cannot read the frames directory of the run: {e}"),
    })?;
    let mut out = Vec::new();
    for entry in rd.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if let Some(num) = name
            .strip_prefix("frame_")
            .and_then(|s| s.strip_suffix(".vtk"))
            && num.len() == 5
            && let Ok(n) = num.parse::<u32>()
        {
            out.push((n, entry.path()));
        }
    }
    if out.is_empty() {
        return Err(SurfaceError::InvalidInput {
            field: dir.display().to_string(),
            message: "no frame_NNNNN.vtk files: not an SPH run directory".into(),
        });
    }
    out.sort();
    Ok(out)
}

/// Read one frame file.
pub fn read_frame(path: &Path) -> Result<ParticleFrame, SurfaceError> {
    let text = std::fs::read_to_string(path).map_err(|e| SurfaceError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    parse_frame(&text).map_err(|(line, message)| SurfaceError::Frame {
        path: path.to_path_buf(),
        line,
        message,
    })
}

/// Parse the text of a frame; errors are `(1-based line, message)`.
pub fn parse_frame(text: &str) -> Result<ParticleFrame, (usize, String)> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let (_, l1) = lines.next().ok_or((1, "empty file".to_string()))?;
    if !l1.starts_with("# vtk DataFile") {
        return Err((
            1,
            format!("expected '# vtk DataFile Version ...', got {l1:?}"),
        ));
    }
    let (_, title) = lines.next().ok_or((2, "missing title line".to_string()))?;
    let mut t_s = None;
    let mut dp_m = None;
    let mut h_m = f64::NAN;
    let mut step = 0;
    for tok in title.split_whitespace() {
        if let Some((k, v)) = tok.split_once('=') {
            let num = v.parse::<f64>().ok().filter(|x| x.is_finite());
            match k {
                "t_s" => t_s = num,
                "dp_m" => dp_m = num.filter(|x| *x > 0.0),
                "h_m" => h_m = num.unwrap_or(f64::NAN),
                "step" => step = v.parse().unwrap_or(0),
                _ => {}
            }
        }
    }
    let t_s = t_s.ok_or((2, format!("title lacks a numeric t_s=: {title:?}")))?;
    let dp_m = dp_m.ok_or((2, format!("title lacks a positive dp_m=: {title:?}")))?;

    // The rest as (line, token) pairs.
    let mut toks = lines.flat_map(|(i, l)| l.split_whitespace().map(move |t| (i, t)));
    let expect = |got: (usize, &str), want: &str| {
        if got.1.eq_ignore_ascii_case(want) {
            Ok(())
        } else {
            Err((got.0, format!("expected {want}, got {:?}", got.1)))
        }
    };
    expect(next_tok(&mut toks, "ASCII")?, "ASCII")?;
    expect(next_tok(&mut toks, "DATASET")?, "DATASET")?;
    expect(next_tok(&mut toks, "POLYDATA")?, "POLYDATA")?;
    expect(next_tok(&mut toks, "POINTS")?, "POINTS")?;
    let (ln, nt) = next_tok(&mut toks, "the number of points")?;
    let n: usize = nt
        .parse()
        .map_err(|_| (ln, format!("expected the number of points, got {nt:?}")))?;
    next_tok(&mut toks, "the points' data type")?;
    let num = |t: (usize, &str)| {
        t.1.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or((t.0, format!("expected a finite number, got {:?}", t.1)))
    };
    let mut positions = Vec::with_capacity(n);
    for _ in 0..n {
        let x = num(next_tok(&mut toks, "a point's x")?)?;
        num(next_tok(&mut toks, "a point's y")?)?;
        let z = num(next_tok(&mut toks, "a point's z")?)?;
        positions.push([x, z]);
    }
    let mut kind: Option<Vec<i32>> = None;
    // Sections until the end.
    while let Some((ln, t)) = toks.next() {
        match t.to_ascii_uppercase().as_str() {
            "VERTICES" => {
                let (l2, c) = next_tok(&mut toks, "the vertex count")?;
                let (l3, s) = next_tok(&mut toks, "the vertex list size")?;
                let _c: usize = c.parse().map_err(|_| (l2, format!("bad count {c:?}")))?;
                let s: usize = s.parse().map_err(|_| (l3, format!("bad size {s:?}")))?;
                for _ in 0..s {
                    next_tok(&mut toks, "vertex indices")?;
                }
            }
            "POINT_DATA" => {
                let (l2, c) = next_tok(&mut toks, "the point count")?;
                if c.parse::<usize>().ok() != Some(n) {
                    return Err((l2, format!("POINT_DATA {c} but POINTS {n}")));
                }
            }
            "SCALARS" => {
                let (_, name) = next_tok(&mut toks, "the array name")?;
                next_tok(&mut toks, "the array type")?;
                // Optional component count, then LOOKUP_TABLE.
                let (mut l2, mut t2) = next_tok(&mut toks, "LOOKUP_TABLE")?;
                if t2.parse::<usize>().is_ok() {
                    (l2, t2) = next_tok(&mut toks, "LOOKUP_TABLE")?;
                }
                expect((l2, t2), "LOOKUP_TABLE")?;
                next_tok(&mut toks, "the lookup table's name")?;
                if name == "kind" {
                    let mut k = Vec::with_capacity(n);
                    for _ in 0..n {
                        let (l, v) = next_tok(&mut toks, "a kind value")?;
                        k.push(
                            v.parse::<i32>()
                                .map_err(|_| (l, format!("expected an integer kind, got {v:?}")))?,
                        );
                    }
                    kind = Some(k);
                } else {
                    for _ in 0..n {
                        next_tok(&mut toks, "a value")?;
                    }
                }
            }
            "VECTORS" | "NORMALS" => {
                next_tok(&mut toks, "the array name")?;
                next_tok(&mut toks, "the array type")?;
                for _ in 0..3 * n {
                    next_tok(&mut toks, "a value")?;
                }
            }
            other => return Err((ln, format!("unexpected token {other:?}"))),
        }
    }
    let kind = kind.ok_or((0, "no 'SCALARS kind int 1' array".to_string()))?;
    Ok(ParticleFrame {
        t_s,
        step,
        dp_m,
        h_m,
        positions,
        kind,
    })
}

fn next_tok<'a>(
    toks: &mut impl Iterator<Item = (usize, &'a str)>,
    what: &str,
) -> Result<(usize, &'a str), (usize, String)> {
    toks.next()
        .ok_or((0usize, format!("unexpected end of file, expected {what}")))
}

/// Write a frame in the same format (for tests, benchmarks and tools that make synthetic
/// frames): density 1000, pressure 0 and zero velocity.
pub fn format_frame(frame: &ParticleFrame) -> String {
    use std::fmt::Write;
    let n = frame.positions.len();
    let mut s = String::with_capacity(64 * n + 256);
    let _ = writeln!(s, "# vtk DataFile Version 3.0");
    let _ = writeln!(
        s,
        "surfbreak sph frame t_s={} step={} dp_m={} h_m={}",
        frame.t_s, frame.step, frame.dp_m, frame.h_m
    );
    let _ = writeln!(s, "ASCII\nDATASET POLYDATA\nPOINTS {n} double");
    for p in &frame.positions {
        let _ = writeln!(s, "{} 0 {}", p[0], p[1]);
    }
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
    let _ = writeln!(
        s,
        "POINT_DATA {n}\nSCALARS kind int 1\nLOOKUP_TABLE default"
    );
    for k in &frame.kind {
        let _ = writeln!(s, "{k}");
    }
    let _ = writeln!(s, "SCALARS id int 1\nLOOKUP_TABLE default");
    for i in 0..n {
        let _ = writeln!(s, "{i}");
    }
    let _ = writeln!(s, "SCALARS density_kg_m3 double 1\nLOOKUP_TABLE default");
    for _ in 0..n {
        let _ = writeln!(s, "1000");
    }
    let _ = writeln!(s, "SCALARS pressure_pa double 1\nLOOKUP_TABLE default");
    for _ in 0..n {
        let _ = writeln!(s, "0");
    }
    let _ = writeln!(s, "VECTORS velocity_m_s double");
    for _ in 0..n {
        let _ = writeln!(s, "0 0 0");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_round_trips_and_errors_name_the_line() {
        let f = ParticleFrame {
            t_s: 1.25,
            step: 40,
            dp_m: 0.02,
            h_m: 0.026,
            positions: vec![[0.1, 0.2], [0.3, -0.4], [5.0, 1.0]],
            kind: vec![0, 1, 0],
        };
        let g = parse_frame(&format_frame(&f)).unwrap();
        assert_eq!(f, g);
        assert_eq!(g.fluid(), vec![[0.1, 0.2], [5.0, 1.0]]);
        let bad = format_frame(&f).replace("0.3 0 -0.4", "0.3 0 abc");
        let (line, msg) = parse_frame(&bad).unwrap_err();
        assert_eq!(line, 7, "{msg}");
        let bad = format_frame(&f).replace("dp_m=0.02", "dp_m=x");
        assert_eq!(parse_frame(&bad).unwrap_err().0, 2);
    }
}
