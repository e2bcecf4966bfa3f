//! CF NetCDF files of 2D fields on a regular x/y grid (used by every stage that writes fields),
//! and a generic NetCDF reader.
//!
//! # Two implementations
//!
//! - [`Backend::Pure`]: the pure-Rust crates `netcdf-reader` / `netcdf-writer`. Always built;
//!   needs no system library. Reads CDF-1/2/5 classic and NetCDF-4 (HDF5) files; writes
//!   classic (CDF-1, or CDF-2 when the file needs 64-bit offsets) or NetCDF-4.
//! - `Backend::C` (cargo feature `netcdf-c`): the georust `netcdf` crate, a binding to the
//!   reference netCDF-C library (`apt-get install libnetcdf-dev`).
//!
//! [`Backend::default()`] is the C library when the feature is on and the pure-Rust crates
//! otherwise; [`read_netcdf`] / [`write_netcdf`] and everything built on them (the grid reader
//! and writer of [`crate::bathymetry`], [`write_cf_grid`]) use it. Both backends go through the
//! same neutral data model ([`NcDataset`]) and the same CF decoding ([`NcVar::decoded`]), so
//! they differ only in how bytes are read and written; the interop tests run every file through
//! [`Backend::all()`].
//!
//! Every file is written atomically (a temporary file renamed onto the target,
//! [`crate::output`]), so a failed write never clobbers an existing file.

use std::path::{Path, PathBuf};

use ndarray::ArrayView2;

/// Errors reading or writing NetCDF.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum NetcdfError {
    /// The file's content is not what a CF grid needs; the message names the variable or attribute.
    #[error("{}: {message}", path.display())]
    BadFile {
        /// The file.
        path: PathBuf,
        /// What was wrong and what was expected.
        message: String,
    },
    /// Reading or writing failed below the format level.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error, as text.
        message: String,
    },
    /// Writing the output failed.
    #[error(transparent)]
    Output(#[from] crate::output::OutputError),
}

impl crate::ErrorClass for NetcdfError {
    fn is_bad_input(&self) -> bool {
        match self {
            NetcdfError::BadFile { .. } => true,
            NetcdfError::Io { .. } => false,
            NetcdfError::Output(e) => crate::ErrorClass::is_bad_input(e),
        }
    }
}

fn bad(path: &Path, message: impl Into<String>) -> NetcdfError {
    NetcdfError::BadFile {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

fn io_err(path: &Path, message: impl Into<String>) -> NetcdfError {
    NetcdfError::Io {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

// ---------------------------------------------------------------------------------------------
// Neutral data model
// ---------------------------------------------------------------------------------------------

/// Storage type of a numeric variable or attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NcKind {
    /// `byte` (i8).
    Byte,
    /// `ubyte` (u8).
    UByte,
    /// `short` (i16).
    Short,
    /// `ushort` (u16).
    UShort,
    /// `int` (i32).
    Int,
    /// `uint` (u32).
    UInt,
    /// `int64`.
    Int64,
    /// `uint64`.
    UInt64,
    /// `float` (f32).
    Float,
    /// `double` (f64).
    Double,
}

impl NcKind {
    /// The CDL name of the type.
    pub fn name(self) -> &'static str {
        match self {
            NcKind::Byte => "byte",
            NcKind::UByte => "ubyte",
            NcKind::Short => "short",
            NcKind::UShort => "ushort",
            NcKind::Int => "int",
            NcKind::UInt => "uint",
            NcKind::Int64 => "int64",
            NcKind::UInt64 => "uint64",
            NcKind::Float => "float",
            NcKind::Double => "double",
        }
    }

    /// Whether the type is an integer type.
    pub fn is_integer(self) -> bool {
        !matches!(self, NcKind::Float | NcKind::Double)
    }

    /// Whether classic (CDF-1/2) files can store this type.
    fn is_classic(self) -> bool {
        matches!(
            self,
            NcKind::Byte | NcKind::Short | NcKind::Int | NcKind::Float | NcKind::Double
        )
    }
}

/// An attribute value: text or numbers (held as f64, with their storage type).
#[derive(Debug, Clone, PartialEq)]
pub enum NcAttr {
    /// A text attribute.
    Text(String),
    /// Numbers of one storage type.
    Numbers(NcKind, Vec<f64>),
    /// An attribute of a type this model does not hold (compound, opaque, ...).
    Other,
}

impl NcAttr {
    /// A text attribute.
    pub fn text(s: impl Into<String>) -> Self {
        NcAttr::Text(s.into())
    }

    /// A single double.
    pub fn double(v: f64) -> Self {
        NcAttr::Numbers(NcKind::Double, vec![v])
    }

    /// The text, if this is a text attribute.
    pub fn as_text(&self) -> Option<&str> {
        match self {
            NcAttr::Text(s) => Some(s),
            _ => None,
        }
    }

    /// The numbers, if this is a numeric attribute.
    pub fn as_numbers(&self) -> Option<&[f64]> {
        match self {
            NcAttr::Numbers(_, v) => Some(v),
            _ => None,
        }
    }

    /// The first number, if this is a non-empty numeric attribute.
    pub fn as_number(&self) -> Option<f64> {
        self.as_numbers().and_then(|v| v.first().copied())
    }
}

/// One variable: its dimensions, attributes and (for numeric variables of rank <= 2) its raw
/// stored values in row-major order, before any CF decoding.
#[derive(Debug, Clone, PartialEq)]
pub struct NcVar {
    /// Variable name.
    pub name: String,
    /// Dimension names, slowest varying first.
    pub dims: Vec<String>,
    /// Dimension lengths.
    pub shape: Vec<usize>,
    /// Storage type; `None` for text, string and user-defined variables.
    pub kind: Option<NcKind>,
    /// Attributes in file order.
    pub attrs: Vec<(String, NcAttr)>,
    /// Raw stored values (not unpacked, not masked), row-major; `None` when not read
    /// (non-numeric variables and variables of rank > 2).
    pub values: Option<Vec<f64>>,
}

impl NcVar {
    /// An attribute by exact name.
    pub fn attr(&self, name: &str) -> Option<&NcAttr> {
        self.attrs.iter().find(|(n, _)| n == name).map(|(_, a)| a)
    }

    /// A text attribute by exact name.
    pub fn attr_text(&self, name: &str) -> Option<&str> {
        self.attr(name).and_then(NcAttr::as_text)
    }

    /// The first number of a numeric attribute by exact name.
    pub fn attr_number(&self, name: &str) -> Option<f64> {
        self.attr(name).and_then(NcAttr::as_number)
    }

    /// Values decoded by the CF conventions (section 8.1 packing, 2.5.1 missing data), as f64
    /// with NaN where there is no data (signed integers with `_Unsigned = "true"` are first
    /// read as unsigned):
    /// raw values equal to `_FillValue` or to any of `missing_value`, outside `valid_min`,
    /// `valid_max` or `valid_range` (compared in raw, packed units as CF says), NaN, or equal to
    /// the netCDF default fill of a float/double variable without `_FillValue` are no-data;
    /// the rest become `raw * scale_factor + add_offset`.
    ///
    /// `None` when the variable's values were not read.
    pub fn decoded(&self) -> Option<Vec<f64>> {
        let raw = self.values.as_ref()?;
        // `_Unsigned = "true"` on a signed integer variable (netCDF-3's way to store unsigned
        // data): raw values, fill and missing values are read as unsigned.
        let wrap = match (self.attr_text("_Unsigned"), self.kind) {
            (Some(u), Some(k)) if u.trim().eq_ignore_ascii_case("true") => match k {
                NcKind::Byte => 256.0,
                NcKind::Short => 65_536.0,
                NcKind::Int => 4_294_967_296.0,
                _ => 0.0,
            },
            _ => 0.0,
        };
        let unsigned = |v: f64| if v < 0.0 { v + wrap } else { v };
        let fill = self.attr_number("_FillValue").map(unsigned);
        let missing: Vec<f64> = self
            .attr("missing_value")
            .and_then(NcAttr::as_numbers)
            .map(|m| m.iter().map(|&v| unsigned(v)).collect())
            .unwrap_or_default();
        let (mut vmin, mut vmax) = (f64::NEG_INFINITY, f64::INFINITY);
        if let Some(r) = self.attr("valid_range").and_then(NcAttr::as_numbers)
            && r.len() == 2
        {
            vmin = r[0];
            vmax = r[1];
        }
        if let Some(v) = self.attr_number("valid_min") {
            vmin = v;
        }
        if let Some(v) = self.attr_number("valid_max") {
            vmax = v;
        }
        let default_fill = match (fill, self.kind) {
            (None, Some(NcKind::Float)) => Some(f64::from(netcdf_writer::NC_FILL_FLOAT)),
            (None, Some(NcKind::Double)) => Some(netcdf_writer::NC_FILL_DOUBLE),
            _ => None,
        };
        let scale = self.attr_number("scale_factor").unwrap_or(1.0);
        let offset = self.attr_number("add_offset").unwrap_or(0.0);
        Some(
            raw.iter()
                .map(|&v| {
                    let v = unsigned(v);
                    let nodata = v.is_nan()
                        || Some(v) == fill
                        || Some(v) == default_fill
                        || missing.contains(&v)
                        || v < vmin
                        || v > vmax;
                    if nodata { f64::NAN } else { v * scale + offset }
                })
                .collect(),
        )
    }
}

/// The contents of a NetCDF file's root group.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NcDataset {
    /// The on-disk format as read ("classic (CDF-1)", "64-bit offset (CDF-2)", "CDF-5",
    /// "NetCDF-4 (HDF5)"); empty for a dataset built in memory.
    pub format: String,
    /// Dimensions `(name, length)`.
    pub dims: Vec<(String, usize)>,
    /// Global attributes.
    pub global: Vec<(String, NcAttr)>,
    /// Variables.
    pub vars: Vec<NcVar>,
}

impl NcDataset {
    /// A variable by exact name.
    pub fn var(&self, name: &str) -> Option<&NcVar> {
        self.vars.iter().find(|v| v.name == name)
    }

    /// A global text attribute by exact name.
    pub fn global_text(&self, name: &str) -> Option<&str> {
        self.global
            .iter()
            .find(|(n, _)| n == name)
            .and_then(|(_, a)| a.as_text())
    }

    /// A one-line summary of the variables (`name(dims) type`), for error messages.
    pub fn summary(&self) -> String {
        if self.vars.is_empty() {
            return "no variables".into();
        }
        self.vars
            .iter()
            .map(|v| {
                format!(
                    "{}({}) {}",
                    v.name,
                    v.dims.join(", "),
                    v.kind.map(NcKind::name).unwrap_or("non-numeric")
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    }
}

/// On-disk format to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NcFileFormat {
    /// Classic: CDF-1, or CDF-2 (64-bit offset) when the data need it. Read by every tool.
    #[default]
    Classic,
    /// NetCDF-4 (HDF5), with deflate compression (level 1-9) of the 2D variables, or none.
    Netcdf4 {
        /// Deflate level 1-9, or `None` for no compression.
        deflate: Option<u8>,
    },
}

/// Which NetCDF implementation reads and writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Backend {
    /// The pure-Rust `netcdf-reader` / `netcdf-writer` crates.
    Pure,
    /// The reference netCDF-C library through the georust `netcdf` crate (feature `netcdf-c`).
    #[cfg(feature = "netcdf-c")]
    C,
}

impl Default for Backend {
    /// The C library when the `netcdf-c` feature is on, the pure-Rust crates otherwise.
    fn default() -> Self {
        #[cfg(feature = "netcdf-c")]
        {
            Backend::C
        }
        #[cfg(not(feature = "netcdf-c"))]
        {
            Backend::Pure
        }
    }
}

impl Backend {
    /// Every backend built into this binary (for tests that must pass on each).
    pub fn all() -> Vec<Backend> {
        vec![
            Backend::Pure,
            #[cfg(feature = "netcdf-c")]
            Backend::C,
        ]
    }

    /// A short name for messages.
    pub fn name(self) -> &'static str {
        match self {
            Backend::Pure => "pure-Rust netcdf-reader/netcdf-writer",
            #[cfg(feature = "netcdf-c")]
            Backend::C => "netCDF-C library",
        }
    }
}

/// The on-disk format from the file's magic bytes, or an error when it is not NetCDF.
fn sniff_format(path: &Path) -> Result<&'static str, NetcdfError> {
    use std::io::Read;
    let mut f = std::fs::File::open(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            bad(path, format!("cannot open: {e}"))
        } else {
            io_err(path, format!("cannot open: {e}"))
        }
    })?;
    let mut magic = [0u8; 8];
    let n = f
        .read(&mut magic)
        .map_err(|e| io_err(path, format!("cannot read: {e}")))?;
    match &magic[..n.min(8)] {
        [b'C', b'D', b'F', 1, ..] => Ok("classic (CDF-1)"),
        [b'C', b'D', b'F', 2, ..] => Ok("64-bit offset (CDF-2)"),
        [b'C', b'D', b'F', 5, ..] => Ok("CDF-5"),
        [0x89, b'H', b'D', b'F', ..] => Ok("NetCDF-4 (HDF5)"),
        _ => Err(bad(
            path,
            "not a NetCDF file (expected the magic bytes of a classic CDF-1/2/5 or a NetCDF-4/HDF5 file)",
        )),
    }
}

/// Read a NetCDF file's root group with the given backend: dimensions, attributes and the raw
/// values of every numeric variable of rank <= 2.
pub fn read_netcdf_with(path: &Path, backend: Backend) -> Result<NcDataset, NetcdfError> {
    let format = sniff_format(path)?;
    let mut ds = match backend {
        Backend::Pure => pure::read(path)?,
        #[cfg(feature = "netcdf-c")]
        Backend::C => c::read(path)?,
    };
    ds.format = format.to_string();
    Ok(ds)
}

/// [`read_netcdf_with`] the default backend.
pub fn read_netcdf(path: &Path) -> Result<NcDataset, NetcdfError> {
    read_netcdf_with(path, Backend::default())
}

/// Check a dataset before writing: dimensions exist, shapes and value counts agree, classic
/// files only hold classic types.
fn validate(path: &Path, ds: &NcDataset, format: NcFileFormat) -> Result<(), NetcdfError> {
    for v in &ds.vars {
        let kind = v
            .kind
            .ok_or_else(|| bad(path, format!("variable {:?} has no numeric type", v.name)))?;
        if format == NcFileFormat::Classic && !kind.is_classic() {
            return Err(bad(
                path,
                format!("variable {:?}: type {} needs NetCDF-4", v.name, kind.name()),
            ));
        }
        let mut n = 1usize;
        for d in &v.dims {
            let len = ds
                .dims
                .iter()
                .find(|(name, _)| name == d)
                .map(|(_, l)| *l)
                .ok_or_else(|| {
                    bad(
                        path,
                        format!("variable {:?} uses undefined dimension {d:?}", v.name),
                    )
                })?;
            n *= len;
        }
        let got = v.values.as_ref().map_or(0, Vec::len);
        if got != n {
            return Err(bad(
                path,
                format!(
                    "variable {:?} has {got} values, its shape needs {n}",
                    v.name
                ),
            ));
        }
    }
    Ok(())
}

/// Write a dataset atomically with the given backend and format.
pub fn write_netcdf_with(
    path: &Path,
    ds: &NcDataset,
    format: NcFileFormat,
    backend: Backend,
) -> Result<(), NetcdfError> {
    validate(path, ds, format)?;
    match backend {
        Backend::Pure => {
            let bytes = pure::to_bytes(path, ds, format)?;
            crate::output::write_atomic(path, &bytes)?;
            Ok(())
        }
        #[cfg(feature = "netcdf-c")]
        Backend::C => crate::output::write_atomic_with_path(path, |tmp| {
            c::write(tmp, ds, format).map_err(|e| match e {
                NetcdfError::Io { message, .. } => io_err(path, message),
                NetcdfError::BadFile { message, .. } => bad(path, message),
                other => other,
            })
        }),
    }
}

/// [`write_netcdf_with`] the default backend.
pub fn write_netcdf(path: &Path, ds: &NcDataset, format: NcFileFormat) -> Result<(), NetcdfError> {
    write_netcdf_with(path, ds, format, Backend::default())
}

// ---------------------------------------------------------------------------------------------
// CF grids
// ---------------------------------------------------------------------------------------------

/// One 2D data variable `name(y, x)` of a CF file.
#[derive(Debug, Clone)]
pub struct CfVar<'a> {
    /// Variable name, e.g. `wave_height`.
    pub name: &'a str,
    /// CF `units`, e.g. `m`, `degree`, `rad m-1`, `1`.
    pub units: &'a str,
    /// CF `long_name`.
    pub long_name: &'a str,
    /// CF `standard_name`, where one exists.
    pub standard_name: Option<&'a str>,
    /// Values, shape (ny, nx); non-finite values are written as `_FillValue`.
    pub data: ArrayView2<'a, f64>,
}

/// How [`write_cf_grid_with`] stores a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CfWriteOptions {
    /// On-disk format.
    pub format: NcFileFormat,
    /// Storage type of the data variables: [`NcKind::Double`] (default: bit-exact round trip)
    /// or [`NcKind::Float`] (half the size, 7 significant digits).
    pub data_kind: NcKind,
    /// Implementation.
    pub backend: Backend,
}

impl Default for CfWriteOptions {
    fn default() -> Self {
        Self {
            format: NcFileFormat::Classic,
            data_kind: NcKind::Double,
            backend: Backend::default(),
        }
    }
}

/// The `_FillValue` written for data variables: the netCDF default fill of the type.
pub const FILL_DOUBLE: f64 = netcdf_writer::NC_FILL_DOUBLE;

/// Build the CF-1.8 dataset of `vars` on the grid `x_m` by `y_m` (see [`write_cf_grid`]).
pub fn cf_grid_dataset(
    path: &Path,
    x_m: &[f64],
    y_m: &[f64],
    vars: &[CfVar<'_>],
    global: &[(&str, &str)],
    data_kind: NcKind,
) -> Result<NcDataset, NetcdfError> {
    let (nx, ny) = (x_m.len(), y_m.len());
    if nx == 0 || ny == 0 {
        return Err(bad(path, "a CF grid needs at least one x and one y"));
    }
    if !matches!(data_kind, NcKind::Float | NcKind::Double) {
        return Err(bad(path, "CF grid data are stored as float or double"));
    }
    for (axis, c) in [("x", x_m), ("y", y_m)] {
        if c.iter().any(|v| !v.is_finite()) {
            return Err(bad(
                path,
                format!("coordinate {axis} has a non-finite value"),
            ));
        }
    }
    let coord = |name: &str, axis: &str, values: &[f64]| NcVar {
        name: name.into(),
        dims: vec![name.into()],
        shape: vec![values.len()],
        kind: Some(NcKind::Double),
        attrs: vec![
            ("units".into(), NcAttr::text("m")),
            ("axis".into(), NcAttr::text(axis)),
            (
                "standard_name".into(),
                NcAttr::text(if axis == "X" {
                    "projection_x_coordinate"
                } else {
                    "projection_y_coordinate"
                }),
            ),
            (
                "long_name".into(),
                NcAttr::text(if axis == "X" {
                    "x coordinate (east), metres"
                } else {
                    "y coordinate (north), metres"
                }),
            ),
        ],
        values: Some(values.to_vec()),
    };
    let mut ds = NcDataset {
        format: String::new(),
        dims: vec![("y".into(), ny), ("x".into(), nx)],
        global: vec![("Conventions".into(), NcAttr::text("CF-1.8"))],
        vars: vec![coord("x", "X", x_m), coord("y", "Y", y_m)],
    };
    for (k, v) in global {
        if *k == "Conventions" {
            continue;
        }
        ds.global.push(((*k).to_string(), NcAttr::text(*v)));
    }
    let fill = match data_kind {
        NcKind::Float => f64::from(netcdf_writer::NC_FILL_FLOAT),
        _ => FILL_DOUBLE,
    };
    for v in vars {
        if v.data.dim() != (ny, nx) {
            return Err(bad(
                path,
                format!(
                    "variable {:?} has shape {:?}, the grid is (ny, nx) = ({ny}, {nx})",
                    v.name,
                    v.data.dim()
                ),
            ));
        }
        if ds.var(v.name).is_some() {
            return Err(bad(path, format!("variable {:?} given twice", v.name)));
        }
        let mut attrs = vec![
            ("units".into(), NcAttr::text(v.units)),
            ("long_name".into(), NcAttr::text(v.long_name)),
        ];
        if let Some(s) = v.standard_name {
            attrs.push(("standard_name".into(), NcAttr::text(s)));
        }
        attrs.push(("_FillValue".into(), NcAttr::Numbers(data_kind, vec![fill])));
        let values: Vec<f64> = v
            .data
            .iter()
            .map(|&z| if z.is_finite() { z } else { fill })
            .collect();
        ds.vars.push(NcVar {
            name: v.name.into(),
            dims: vec!["y".into(), "x".into()],
            shape: vec![ny, nx],
            kind: Some(data_kind),
            attrs,
            values: Some(values),
        });
    }
    Ok(ds)
}

/// Write `vars` on the grid `x_m` (nx) by `y_m` (ny) as a CF-1.8 NetCDF file, atomically.
/// `global` are extra global attributes (`title`, `source`, `history`, `comment`, ...).
///
/// The file has coordinate variables `x(x)` and `y(y)` (double, `units = "m"`, `axis`,
/// `standard_name = projection_x/y_coordinate`) and one double variable `name(y, x)` per
/// [`CfVar`] with `units`, `long_name`, `standard_name` and `_FillValue` where the data are not
/// finite. Classic format, default backend; see [`write_cf_grid_with`] for the options.
pub fn write_cf_grid(
    path: &Path,
    x_m: &[f64],
    y_m: &[f64],
    vars: &[CfVar<'_>],
    global: &[(&str, &str)],
) -> Result<(), NetcdfError> {
    write_cf_grid_with(path, x_m, y_m, vars, global, &CfWriteOptions::default())
}

/// [`write_cf_grid`] with a chosen format, data type and backend.
pub fn write_cf_grid_with(
    path: &Path,
    x_m: &[f64],
    y_m: &[f64],
    vars: &[CfVar<'_>],
    global: &[(&str, &str)],
    options: &CfWriteOptions,
) -> Result<(), NetcdfError> {
    let ds = cf_grid_dataset(path, x_m, y_m, vars, global, options.data_kind)?;
    write_netcdf_with(path, &ds, options.format, options.backend)
}

// ---------------------------------------------------------------------------------------------
// Pure-Rust backend
// ---------------------------------------------------------------------------------------------

mod pure {
    use super::*;
    use netcdf_reader::{NcAttrValue, NcFile, NcType};
    use netcdf_writer::{NcFileBuilder, NcWriteFormat, NcWriteOptions};

    fn kind_of(t: &NcType) -> Option<NcKind> {
        Some(match t {
            NcType::Byte => NcKind::Byte,
            NcType::UByte => NcKind::UByte,
            NcType::Short => NcKind::Short,
            NcType::UShort => NcKind::UShort,
            NcType::Int => NcKind::Int,
            NcType::UInt => NcKind::UInt,
            NcType::Int64 => NcKind::Int64,
            NcType::UInt64 => NcKind::UInt64,
            NcType::Float => NcKind::Float,
            NcType::Double => NcKind::Double,
            _ => return None,
        })
    }

    fn attr_of(v: &NcAttrValue) -> NcAttr {
        let nums = |k: NcKind| NcAttr::Numbers(k, v.as_f64_vec().unwrap_or_default());
        match v {
            NcAttrValue::Chars(_) | NcAttrValue::Strings(_) => match v.as_string() {
                Some(s) => NcAttr::Text(s),
                None => NcAttr::Other,
            },
            NcAttrValue::Bytes(_) => nums(NcKind::Byte),
            NcAttrValue::UBytes(_) => nums(NcKind::UByte),
            NcAttrValue::Shorts(_) => nums(NcKind::Short),
            NcAttrValue::UShorts(_) => nums(NcKind::UShort),
            NcAttrValue::Ints(_) => nums(NcKind::Int),
            NcAttrValue::UInts(_) => nums(NcKind::UInt),
            NcAttrValue::Int64s(_) => nums(NcKind::Int64),
            NcAttrValue::UInt64s(_) => nums(NcKind::UInt64),
            NcAttrValue::Floats(_) => nums(NcKind::Float),
            NcAttrValue::Doubles(_) => nums(NcKind::Double),
            _ => NcAttr::Other,
        }
    }

    pub(super) fn read(path: &Path) -> Result<NcDataset, NetcdfError> {
        let f = NcFile::open(path).map_err(|e| bad(path, format!("cannot read NetCDF: {e}")))?;
        let e = |e: netcdf_reader::Error| bad(path, format!("cannot read NetCDF: {e}"));
        let mut ds = NcDataset {
            dims: f
                .dimensions()
                .map_err(e)?
                .iter()
                .map(|d| (d.name.clone(), d.size as usize))
                .collect(),
            global: f
                .global_attributes()
                .map_err(e)?
                .iter()
                .map(|a| (a.name.clone(), attr_of(&a.value)))
                .collect(),
            ..Default::default()
        };
        for v in f.variables().map_err(e)? {
            let kind = kind_of(v.dtype());
            let dims: Vec<String> = v.dimensions().iter().map(|d| d.name.clone()).collect();
            let shape: Vec<usize> = v.shape().iter().map(|&s| s as usize).collect();
            let values = if kind.is_some() && dims.len() <= 2 {
                let a = f.read_variable_as_f64(v.name()).map_err(|err| {
                    bad(
                        path,
                        format!("cannot read the values of variable {:?}: {err}", v.name()),
                    )
                })?;
                Some(a.iter().copied().collect())
            } else {
                None
            };
            ds.vars.push(NcVar {
                name: v.name().to_string(),
                dims,
                shape,
                kind,
                attrs: v
                    .attributes()
                    .iter()
                    .map(|a| (a.name.clone(), attr_of(&a.value)))
                    .collect(),
                values,
            });
        }
        Ok(ds)
    }

    fn attr_value(a: &NcAttr) -> Option<NcAttrValue> {
        Some(match a {
            NcAttr::Text(s) => NcAttrValue::Chars(s.clone()),
            NcAttr::Numbers(k, v) => match k {
                NcKind::Byte => NcAttrValue::Bytes(v.iter().map(|&x| x as i8).collect()),
                NcKind::UByte => NcAttrValue::UBytes(v.iter().map(|&x| x as u8).collect()),
                NcKind::Short => NcAttrValue::Shorts(v.iter().map(|&x| x as i16).collect()),
                NcKind::UShort => NcAttrValue::UShorts(v.iter().map(|&x| x as u16).collect()),
                NcKind::Int => NcAttrValue::Ints(v.iter().map(|&x| x as i32).collect()),
                NcKind::UInt => NcAttrValue::UInts(v.iter().map(|&x| x as u32).collect()),
                NcKind::Int64 => NcAttrValue::Int64s(v.iter().map(|&x| x as i64).collect()),
                NcKind::UInt64 => NcAttrValue::UInt64s(v.iter().map(|&x| x as u64).collect()),
                NcKind::Float => NcAttrValue::Floats(v.iter().map(|&x| x as f32).collect()),
                NcKind::Double => NcAttrValue::Doubles(v.clone()),
            },
            NcAttr::Other => return None,
        })
    }

    pub(super) fn to_bytes(
        path: &Path,
        ds: &NcDataset,
        format: NcFileFormat,
    ) -> Result<Vec<u8>, NetcdfError> {
        let e = |e: netcdf_writer::Error| io_err(path, format!("NetCDF writer: {e}"));
        let mut b = NcFileBuilder::new();
        let mut dim_ids = Vec::new();
        for (name, len) in &ds.dims {
            dim_ids.push((name.clone(), b.add_dimension(name, *len as u64).map_err(e)?));
        }
        for (name, a) in &ds.global {
            if let Some(v) = attr_value(a) {
                b.add_attribute(name, v).map_err(e)?;
            }
        }
        for v in &ds.vars {
            let ids: Vec<_> = v
                .dims
                .iter()
                .map(|d| {
                    dim_ids
                        .iter()
                        .find(|(n, _)| n == d)
                        .map(|(_, id)| *id)
                        .expect("validated")
                })
                .collect();
            let kind = v.kind.expect("validated");
            let values = v.values.as_deref().expect("validated");
            macro_rules! typed {
                ($t:ty) => {{
                    let id = b.add_variable::<$t>(&v.name, &ids).map_err(e)?;
                    for (name, a) in &v.attrs {
                        if name == "_FillValue" {
                            if let Some(f) = a.as_number() {
                                b.set_variable_fill_value::<$t>(id, f as $t).map_err(e)?;
                            }
                        } else if let Some(av) = attr_value(a) {
                            b.add_variable_attribute(id, name, av).map_err(e)?;
                        }
                    }
                    if let NcFileFormat::Netcdf4 {
                        deflate: Some(level),
                    } = format
                        && v.dims.len() == 2
                    {
                        b.set_variable_chunking(
                            id,
                            v.shape.iter().map(|&s| s as u64).collect::<Vec<_>>(),
                        )
                        .map_err(e)?;
                        b.set_variable_deflate(id, Some(level.clamp(1, 9)), true)
                            .map_err(e)?;
                    }
                    let data: Vec<$t> = values.iter().map(|&x| x as $t).collect();
                    b.write_variable(id, &data).map_err(e)?;
                }};
            }
            match kind {
                NcKind::Byte => typed!(i8),
                NcKind::UByte => typed!(u8),
                NcKind::Short => typed!(i16),
                NcKind::UShort => typed!(u16),
                NcKind::Int => typed!(i32),
                NcKind::UInt => typed!(u32),
                NcKind::Int64 => typed!(i64),
                NcKind::UInt64 => typed!(u64),
                NcKind::Float => typed!(f32),
                NcKind::Double => typed!(f64),
            }
        }
        let options = NcWriteOptions {
            format: match format {
                NcFileFormat::Classic => NcWriteFormat::AutoClassic,
                NcFileFormat::Netcdf4 { .. } => NcWriteFormat::Nc4,
            },
        };
        Ok(b.to_vec(options).map_err(e)?.1)
    }
}

// ---------------------------------------------------------------------------------------------
// netCDF-C backend
// ---------------------------------------------------------------------------------------------

#[cfg(feature = "netcdf-c")]
mod c {
    use super::*;
    use netcdf::AttributeValue as AV;
    use netcdf::types::{FloatType, IntType, NcVariableType as VT};

    fn kind_of(t: &VT) -> Option<NcKind> {
        Some(match t {
            VT::Int(IntType::I8) => NcKind::Byte,
            VT::Int(IntType::U8) => NcKind::UByte,
            VT::Int(IntType::I16) => NcKind::Short,
            VT::Int(IntType::U16) => NcKind::UShort,
            VT::Int(IntType::I32) => NcKind::Int,
            VT::Int(IntType::U32) => NcKind::UInt,
            VT::Int(IntType::I64) => NcKind::Int64,
            VT::Int(IntType::U64) => NcKind::UInt64,
            VT::Float(FloatType::F32) => NcKind::Float,
            VT::Float(FloatType::F64) => NcKind::Double,
            _ => return None,
        })
    }

    fn vt_of(k: NcKind) -> VT {
        match k {
            NcKind::Byte => VT::Int(IntType::I8),
            NcKind::UByte => VT::Int(IntType::U8),
            NcKind::Short => VT::Int(IntType::I16),
            NcKind::UShort => VT::Int(IntType::U16),
            NcKind::Int => VT::Int(IntType::I32),
            NcKind::UInt => VT::Int(IntType::U32),
            NcKind::Int64 => VT::Int(IntType::I64),
            NcKind::UInt64 => VT::Int(IntType::U64),
            NcKind::Float => VT::Float(FloatType::F32),
            NcKind::Double => VT::Float(FloatType::F64),
        }
    }

    fn attr_of(v: AV) -> NcAttr {
        fn n<T: Copy + Into<f64>>(k: NcKind, v: &[T]) -> NcAttr {
            NcAttr::Numbers(k, v.iter().map(|&x| x.into()).collect())
        }
        match v {
            AV::Str(s) => NcAttr::Text(s),
            AV::Strs(s) if s.len() == 1 => NcAttr::Text(s[0].clone()),
            AV::Schar(x) => n(NcKind::Byte, &[x]),
            AV::Schars(x) => n(NcKind::Byte, &x),
            AV::Uchar(x) => n(NcKind::UByte, &[x]),
            AV::Uchars(x) => n(NcKind::UByte, &x),
            AV::Short(x) => n(NcKind::Short, &[x]),
            AV::Shorts(x) => n(NcKind::Short, &x),
            AV::Ushort(x) => n(NcKind::UShort, &[x]),
            AV::Ushorts(x) => n(NcKind::UShort, &x),
            AV::Int(x) => n(NcKind::Int, &[x]),
            AV::Ints(x) => n(NcKind::Int, &x),
            AV::Uint(x) => n(NcKind::UInt, &[x]),
            AV::Uints(x) => n(NcKind::UInt, &x),
            AV::Longlong(x) => NcAttr::Numbers(NcKind::Int64, vec![x as f64]),
            AV::Longlongs(x) => {
                NcAttr::Numbers(NcKind::Int64, x.iter().map(|&v| v as f64).collect())
            }
            AV::Ulonglong(x) => NcAttr::Numbers(NcKind::UInt64, vec![x as f64]),
            AV::Ulonglongs(x) => {
                NcAttr::Numbers(NcKind::UInt64, x.iter().map(|&v| v as f64).collect())
            }
            AV::Float(x) => n(NcKind::Float, &[x]),
            AV::Floats(x) => n(NcKind::Float, &x),
            AV::Double(x) => n(NcKind::Double, &[x]),
            AV::Doubles(x) => n(NcKind::Double, &x),
            AV::Strs(_) => NcAttr::Other,
        }
    }

    pub(super) fn read(path: &Path) -> Result<NcDataset, NetcdfError> {
        let e = |e: netcdf::Error| bad(path, format!("cannot read NetCDF (netCDF-C): {e}"));
        let f = netcdf::open(path).map_err(e)?;
        let mut ds = NcDataset {
            dims: f.dimensions().map(|d| (d.name(), d.len())).collect(),
            ..Default::default()
        };
        for a in f.attributes() {
            ds.global
                .push((a.name().to_string(), attr_of(a.value().map_err(e)?)));
        }
        for v in f.variables() {
            let kind = kind_of(&v.vartype());
            let dims: Vec<String> = v.dimensions().iter().map(|d| d.name()).collect();
            let shape: Vec<usize> = v.dimensions().iter().map(|d| d.len()).collect();
            let mut attrs = Vec::new();
            for a in v.attributes() {
                attrs.push((a.name().to_string(), attr_of(a.value().map_err(e)?)));
            }
            let values = if kind.is_some() && dims.len() <= 2 {
                Some(v.get_values::<f64, _>(..).map_err(|err| {
                    bad(
                        path,
                        format!(
                            "cannot read the values of variable {:?} (netCDF-C): {err}",
                            v.name()
                        ),
                    )
                })?)
            } else {
                None
            };
            ds.vars.push(NcVar {
                name: v.name(),
                dims,
                shape,
                kind,
                attrs,
                values,
            });
        }
        Ok(ds)
    }

    fn attr_value(a: &NcAttr) -> Option<AV> {
        Some(match a {
            NcAttr::Text(s) => AV::Str(s.clone()),
            NcAttr::Numbers(k, v) => match k {
                NcKind::Byte => AV::Schars(v.iter().map(|&x| x as i8).collect()),
                NcKind::UByte => AV::Uchars(v.iter().map(|&x| x as u8).collect()),
                NcKind::Short => AV::Shorts(v.iter().map(|&x| x as i16).collect()),
                NcKind::UShort => AV::Ushorts(v.iter().map(|&x| x as u16).collect()),
                NcKind::Int => AV::Ints(v.iter().map(|&x| x as i32).collect()),
                NcKind::UInt => AV::Uints(v.iter().map(|&x| x as u32).collect()),
                NcKind::Int64 => AV::Longlongs(v.iter().map(|&x| x as i64).collect()),
                NcKind::UInt64 => AV::Ulonglongs(v.iter().map(|&x| x as u64).collect()),
                NcKind::Float => AV::Floats(v.iter().map(|&x| x as f32).collect()),
                NcKind::Double => AV::Doubles(v.clone()),
            },
            NcAttr::Other => return None,
        })
    }

    pub(super) fn write(
        tmp: &Path,
        ds: &NcDataset,
        format: NcFileFormat,
    ) -> Result<(), NetcdfError> {
        let e = |e: netcdf::Error| io_err(tmp, format!("netCDF-C: {e}"));
        let options = match format {
            NcFileFormat::Classic => netcdf::Options::_64BIT_OFFSET,
            NcFileFormat::Netcdf4 { .. } => netcdf::Options::NETCDF4,
        };
        let mut f = netcdf::create_with(tmp, options).map_err(e)?;
        for (name, len) in &ds.dims {
            f.add_dimension(name, *len).map_err(e)?;
        }
        for (name, a) in &ds.global {
            if let Some(v) = attr_value(a) {
                f.add_attribute(name, v).map_err(e)?;
            }
        }
        for v in &ds.vars {
            let kind = v.kind.expect("validated");
            let dims: Vec<&str> = v.dims.iter().map(String::as_str).collect();
            let mut var = f
                .add_variable_with_type(&v.name, &dims, &vt_of(kind))
                .map_err(e)?;
            for (name, a) in &v.attrs {
                if name == "_FillValue" {
                    if let Some(x) = a.as_number() {
                        match kind {
                            NcKind::Byte => var.set_fill_value(x as i8),
                            NcKind::UByte => var.set_fill_value(x as u8),
                            NcKind::Short => var.set_fill_value(x as i16),
                            NcKind::UShort => var.set_fill_value(x as u16),
                            NcKind::Int => var.set_fill_value(x as i32),
                            NcKind::UInt => var.set_fill_value(x as u32),
                            NcKind::Int64 => var.set_fill_value(x as i64),
                            NcKind::UInt64 => var.set_fill_value(x as u64),
                            NcKind::Float => var.set_fill_value(x as f32),
                            NcKind::Double => var.set_fill_value(x),
                        }
                        .map_err(e)?;
                    }
                } else if let Some(av) = attr_value(a) {
                    var.put_attribute(name, av).map_err(e)?;
                }
            }
            if let NcFileFormat::Netcdf4 {
                deflate: Some(level),
            } = format
                && v.dims.len() == 2
            {
                var.set_compression(i32::from(level.clamp(1, 9)), true)
                    .map_err(e)?;
            }
        }
        if format == NcFileFormat::Classic {
            f.enddef().map_err(e)?;
        }
        for v in &ds.vars {
            let values = v.values.as_deref().expect("validated");
            let mut var = f.variable_mut(&v.name).expect("just defined");
            macro_rules! put {
                ($t:ty) => {{
                    let data: Vec<$t> = values.iter().map(|&x| x as $t).collect();
                    var.put_values(&data, ..).map_err(e)?
                }};
            }
            match v.kind.expect("validated") {
                NcKind::Byte => put!(i8),
                NcKind::UByte => put!(u8),
                NcKind::Short => put!(i16),
                NcKind::UShort => put!(u16),
                NcKind::Int => put!(i32),
                NcKind::UInt => put!(u32),
                NcKind::Int64 => put!(i64),
                NcKind::UInt64 => put!(u64),
                NcKind::Float => put!(f32),
                NcKind::Double => put!(f64),
            }
        }
        f.close().map_err(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn netcdf_decoding_follows_cf() {
        // Packed shorts: z = raw * 0.01 + 5, fill -32768, missing -32767, valid_min -30000.
        let v = NcVar {
            name: "z".into(),
            dims: vec!["x".into()],
            shape: vec![5],
            kind: Some(NcKind::Short),
            attrs: vec![
                ("scale_factor".into(), NcAttr::double(0.01)),
                ("add_offset".into(), NcAttr::double(5.0)),
                (
                    "_FillValue".into(),
                    NcAttr::Numbers(NcKind::Short, vec![-32768.0]),
                ),
                (
                    "missing_value".into(),
                    NcAttr::Numbers(NcKind::Short, vec![-32767.0]),
                ),
                (
                    "valid_min".into(),
                    NcAttr::Numbers(NcKind::Short, vec![-30000.0]),
                ),
            ],
            values: Some(vec![100.0, -32768.0, -32767.0, -30001.0, -250.0]),
        };
        let d = v.decoded().unwrap();
        assert_eq!(d[0], 100.0 * 0.01 + 5.0);
        assert!(d[1].is_nan() && d[2].is_nan() && d[3].is_nan());
        assert_eq!(d[4], -250.0 * 0.01 + 5.0);
        // _Unsigned bytes: raw -1 is 255, raw -128 is 128 (and the fill -1 means 255).
        let u = NcVar {
            kind: Some(NcKind::Byte),
            attrs: vec![
                ("_Unsigned".into(), NcAttr::text("true")),
                (
                    "_FillValue".into(),
                    NcAttr::Numbers(NcKind::Byte, vec![-1.0]),
                ),
            ],
            values: Some(vec![-128.0, 5.0, -1.0]),
            ..v.clone()
        };
        let d = u.decoded().unwrap();
        assert_eq!(&d[..2], &[128.0, 5.0]);
        assert!(d[2].is_nan());
        // A float variable without _FillValue: the netCDF default fill is no-data.
        let mut f = v.clone();
        f.kind = Some(NcKind::Float);
        f.attrs.clear();
        f.values = Some(vec![1.5, f64::from(netcdf_writer::NC_FILL_FLOAT)]);
        let d = f.decoded().unwrap();
        assert_eq!(d[0], 1.5);
        assert!(d[1].is_nan());
    }
}
