//! Binary checkpoints with the exact f64 bits of the state, so that `--resume` continues
//! bit-for-bit. Layout: magic, a JSON header (case name, overrides, counters as integer bits,
//! array lengths), then little-endian arrays.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{SphError, SphWorld};

const MAGIC: &[u8; 16] = b"SURFBREAK-SPH-1\n";

/// Run-driver state stored beside the world (output counters and accumulated table rows).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunState {
    /// Outputs written so far.
    pub n_out: u64,
    /// energy.csv rows (7 values each).
    pub energy: Vec<[f64; 7]>,
    /// diagnostics.csv rows (5 values each).
    pub diag: Vec<[f64; 5]>,
    /// The case probe's rows.
    pub probe: Vec<Vec<f64>>,
}

#[derive(Serialize, Deserialize)]
struct Header {
    case: String,
    overrides: Vec<(String, String)>,
    t_bits: u64,
    dt_bits: u64,
    step: u64,
    diss_bits: u64,
    #[serde(default)]
    wall_work_bits: u64,
    #[serde(default)]
    droplet_resets: u64,
    last_bits: [u64; 5],
    pc_started: bool,
    n_fluid: usize,
    n_bound: usize,
    n_out: u64,
    n_energy: usize,
    n_diag: usize,
    n_probe: usize,
    #[serde(default)]
    probe_width: usize,
    /// The length of every probe row, when they differ (a crest probe's rows hold as many
    /// crests as each output found); empty when every row is `probe_width` long.
    #[serde(default)]
    probe_lens: Vec<usize>,
}

fn put(buf: &mut Vec<u8>, v: &[f64]) {
    for x in v {
        buf.extend_from_slice(&x.to_bits().to_le_bytes());
    }
}

/// Encode a checkpoint.
pub fn encode(case: &str, overrides: &[(String, String)], w: &SphWorld, rs: &RunState) -> Vec<u8> {
    let l = &w.last;
    let hdr = Header {
        case: case.to_string(),
        overrides: overrides.to_vec(),
        t_bits: w.t_s.to_bits(),
        dt_bits: w.dt_s.to_bits(),
        step: w.step,
        diss_bits: w.dissipated_j.to_bits(),
        wall_work_bits: w.wall_work_j.to_bits(),
        droplet_resets: w.droplet_resets,
        last_bits: [l.a_max, l.sig_max, l.v_max, l.loss_w, l.wall_pot_j].map(f64::to_bits),
        pc_started: w.pc_started,
        n_fluid: w.fluid.len(),
        n_bound: w.bound.len(),
        n_out: rs.n_out,
        n_energy: rs.energy.len(),
        n_diag: rs.diag.len(),
        n_probe: rs.probe.len(),
        probe_width: rs.probe.first().map_or(0, |r| r.len()),
        probe_lens: {
            let w0 = rs.probe.first().map_or(0, |r| r.len());
            if rs.probe.iter().all(|r| r.len() == w0) {
                Vec::new()
            } else {
                rs.probe.iter().map(|r| r.len()).collect()
            }
        },
    };
    let json = serde_json::to_vec(&hdr).expect("header serialises");
    let mut buf = Vec::new();
    buf.extend_from_slice(MAGIC);
    buf.extend_from_slice(&(json.len() as u64).to_le_bytes());
    buf.extend_from_slice(&json);
    for s in [&w.fluid, &w.bound] {
        for v in [&s.x, &s.z, &s.u, &s.w, &s.rho, &s.ax, &s.az, &s.drho] {
            put(&mut buf, v);
        }
        for v in [&s.id, &s.cell] {
            for x in v.iter() {
                buf.extend_from_slice(&x.to_le_bytes());
            }
        }
    }
    for v in [&w.bound.x_ref, &w.bound.z_ref, &w.bound.nx, &w.bound.nz] {
        put(&mut buf, v);
    }
    for x in &w.bound.group {
        buf.extend_from_slice(&x.to_le_bytes());
    }
    for r in &rs.energy {
        put(&mut buf, r);
    }
    for r in &rs.diag {
        put(&mut buf, r);
    }
    for r in &rs.probe {
        put(&mut buf, r);
    }
    buf
}

/// A checkpoint's case name, its overrides and the file's bytes.
pub type CheckpointHeader = (String, Vec<(String, String)>, Vec<u8>);

/// Read a checkpoint: the case name and overrides stored in it, and its bytes.
pub fn read_header(path: &Path) -> Result<CheckpointHeader, SphError> {
    let bad = |m: &str| SphError::Checkpoint {
        path: path.display().to_string(),
        message: m.to_string(),
    };
    let bytes = std::fs::read(path).map_err(|e| bad(&e.to_string()))?;
    if bytes.len() < 24 || &bytes[..16] != MAGIC {
        return Err(bad("not a surfbreak SPH checkpoint (wrong magic)"));
    }
    let n = u64::from_le_bytes(bytes[16..24].try_into().unwrap()) as usize;
    let json = bytes
        .get(24..24 + n)
        .ok_or_else(|| bad("truncated header"))?;
    let hdr: Header = serde_json::from_slice(json).map_err(|e| bad(&e.to_string()))?;
    Ok((hdr.case, hdr.overrides, bytes))
}

struct Reader<'a> {
    b: &'a [u8],
    pos: usize,
}

impl Reader<'_> {
    fn f64s(&mut self, n: usize) -> Option<Vec<f64>> {
        let end = self.pos.checked_add(n.checked_mul(8)?)?;
        let s = self.b.get(self.pos..end)?;
        self.pos = end;
        Some(
            s.chunks_exact(8)
                .map(|c| f64::from_bits(u64::from_le_bytes(c.try_into().unwrap())))
                .collect(),
        )
    }
    fn u32s(&mut self, n: usize) -> Option<Vec<u32>> {
        let end = self.pos.checked_add(n.checked_mul(4)?)?;
        let s = self.b.get(self.pos..end)?;
        self.pos = end;
        Some(
            s.chunks_exact(4)
                .map(|c| u32::from_le_bytes(c.try_into().unwrap()))
                .collect(),
        )
    }
}

/// Load the state of checkpoint `bytes` (from [`read_header`]) into a world built from the
/// same case and overrides. Returns the run-driver state.
pub fn restore(path: &Path, bytes: &[u8], w: &mut SphWorld) -> Result<RunState, SphError> {
    let bad = |m: &str| SphError::Checkpoint {
        path: path.display().to_string(),
        message: m.to_string(),
    };
    let n = u64::from_le_bytes(bytes[16..24].try_into().unwrap()) as usize;
    let hdr: Header =
        serde_json::from_slice(&bytes[24..24 + n]).map_err(|e| bad(&e.to_string()))?;
    if hdr.n_fluid != w.fluid.len() || hdr.n_bound != w.bound.len() {
        return Err(bad(&format!(
            "particle counts {} fluid / {} boundary do not match the case ({} / {}): was dp_m changed?",
            hdr.n_fluid,
            hdr.n_bound,
            w.fluid.len(),
            w.bound.len()
        )));
    }
    let mut r = Reader {
        b: bytes,
        pos: 24 + n,
    };
    let short = || bad("truncated data");
    for (set, len) in [(&mut w.fluid, hdr.n_fluid), (&mut w.bound, hdr.n_bound)] {
        for v in [
            &mut set.x,
            &mut set.z,
            &mut set.u,
            &mut set.w,
            &mut set.rho,
            &mut set.ax,
            &mut set.az,
            &mut set.drho,
        ] {
            *v = r.f64s(len).ok_or_else(short)?;
        }
        set.id = r.u32s(len).ok_or_else(short)?;
        set.cell = r.u32s(len).ok_or_else(short)?;
    }
    let nb = hdr.n_bound;
    w.bound.x_ref = r.f64s(nb).ok_or_else(short)?;
    w.bound.z_ref = r.f64s(nb).ok_or_else(short)?;
    w.bound.nx = r.f64s(nb).ok_or_else(short)?;
    w.bound.nz = r.f64s(nb).ok_or_else(short)?;
    w.bound.group = r.u32s(nb).ok_or_else(short)?;
    let mut rs = RunState {
        n_out: hdr.n_out,
        ..Default::default()
    };
    let e = r.f64s(7 * hdr.n_energy).ok_or_else(short)?;
    rs.energy = e.chunks_exact(7).map(|c| c.try_into().unwrap()).collect();
    let d = r.f64s(5 * hdr.n_diag).ok_or_else(short)?;
    rs.diag = d.chunks_exact(5).map(|c| c.try_into().unwrap()).collect();
    if !hdr.probe_lens.is_empty() {
        if hdr.probe_lens.len() != hdr.n_probe {
            return Err(bad(&format!(
                "{} probe row lengths for {} rows",
                hdr.probe_lens.len(),
                hdr.n_probe
            )));
        }
        rs.probe = hdr
            .probe_lens
            .iter()
            .map(|&len| r.f64s(len).ok_or_else(short))
            .collect::<Result<_, _>>()?;
    } else {
        let pw = if hdr.n_probe > 0 { hdr.probe_width } else { 0 };
        if hdr.n_probe > 0 && pw == 0 {
            return Err(bad("probe rows without a width"));
        }
        let p = r.f64s(pw * hdr.n_probe).ok_or_else(short)?;
        rs.probe = if pw > 0 {
            p.chunks_exact(pw).map(|c| c.to_vec()).collect()
        } else {
            Vec::new()
        };
    }
    w.t_s = f64::from_bits(hdr.t_bits);
    w.dt_s = f64::from_bits(hdr.dt_bits);
    w.step = hdr.step;
    w.dissipated_j = f64::from_bits(hdr.diss_bits);
    w.wall_work_j = f64::from_bits(hdr.wall_work_bits);
    w.droplet_resets = hdr.droplet_resets;
    let l = hdr.last_bits.map(f64::from_bits);
    w.last = super::world::EvalSummary {
        a_max: l[0],
        sig_max: l[1],
        v_max: l[2],
        loss_w: l[3],
        wall_pot_j: l[4],
        ..Default::default()
    };
    w.pc_started = hdr.pc_started;
    w.resume_sorted();
    Ok(rs)
}

/// Write a checkpoint atomically.
pub fn write(
    path: &Path,
    case: &str,
    overrides: &[(String, String)],
    w: &SphWorld,
    rs: &RunState,
) -> Result<(), SphError> {
    crate::output::write_atomic(path, &encode(case, overrides, w, rs))?;
    Ok(())
}
