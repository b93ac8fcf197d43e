//! `snapshots.xdmf`: an XDMF 3 index of `snapshots.h5`, so ParaView (and meshio) open a run
//! as a time series of particle clouds without a plug-in.
//!
//! ```text
//! <Xdmf Version="3.0"><Domain>
//!   <Grid Name="particles" GridType="Collection" CollectionType="Temporal">
//!     <Grid Name="000003" GridType="Uniform">
//!       <Time Value="6e-6"/>
//!       <Topology TopologyType="Polyvertex" NumberOfElements="N" NodesPerElement="1">
//!         <DataItem …>snapshots.xdmf.h5:/polyvertex_N</DataItem>     (0 … N−1)
//!       <Geometry GeometryType="XY">                                   (XYZ in 3D and 1D)
//!         <DataItem … Dimensions="N 2">snapshots.h5:/output/000003/position</DataItem>
//!       <Attribute Name="density" AttributeType="Scalar" Center="Node"> <DataItem …/>
//!       …   one Attribute per dataset: Scalar [N], Vector [N, k], Tensor [N, 3, 3], Matrix else
//! ```
//!
//! Every number lives in the HDF5 files; the XML only points into them. The vertex lists of the
//! Polyvertex topology (meshio needs one; ParaView accepts it) are not part of the snapshot
//! layout: they go to the small side file `snapshots.xdmf.h5`, one dataset per particle count.
//! In 1D the side file also holds each output's points as (x, 0, 0), `xyz_<group>` [N, 3]: both
//! readers need a 2- or 3-component geometry, and meshio knows no `X_Y_Z` geometry that could
//! join the snapshot's x to zeros (1D runs are small, so the copy is too). The writer keeps only
//! names and shapes in memory (and, in 1D, those points) and rewrites both files atomically.
//!
//! A run with rigid bodies (a `[satellite]`) has a second temporal collection, `rigid_bodies`:
//! per output, the bodies as points at `rigid/center_of_mass`, every numeric `rigid/…` row
//! (mass, velocities, orientation, box) as an attribute.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use hdf5_pure::FileBuilder;

use super::snapshot::{group_name, FieldData, Frame};
use super::{atomic, IoError};

/// XDMF number type and byte precision of a stored field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NumberType {
    /// IEEE double (`Float`, 8).
    F64,
    /// Unsigned 64-bit (`UInt`, 8).
    U64,
    /// Unsigned 32-bit (`UInt`, 4).
    U32,
    /// Signed 64-bit (`Int`, 8).
    I64,
    /// Unsigned 8-bit (`UChar`, 1).
    U8,
}

impl NumberType {
    /// The `NumberType` and `Precision` attributes of a DataItem.
    pub fn xdmf(self) -> (&'static str, u8) {
        match self {
            NumberType::F64 => ("Float", 8),
            NumberType::U64 => ("UInt", 8),
            NumberType::U32 => ("UInt", 4),
            NumberType::I64 => ("Int", 8),
            NumberType::U8 => ("UChar", 1),
        }
    }

    fn of(field: &FieldData) -> Self {
        match field {
            FieldData::F64 { .. } => NumberType::F64,
            FieldData::U64(_) => NumberType::U64,
            FieldData::U32(_) => NumberType::U32,
            FieldData::I64(_) => NumberType::I64,
            FieldData::U8(_) => NumberType::U8,
            // Strings are never indexed (see `XdmfWriter::entry`); a placeholder type.
            FieldData::Str(_) => NumberType::U32,
        }
    }
}

/// What the index remembers of one dataset: its name, type and shape.
#[derive(Clone, Debug, PartialEq)]
struct FieldEntry {
    name: String,
    number: NumberType,
    shape: Vec<usize>,
}

/// What the index remembers of one output group (from [`XdmfWriter::entry`]).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameEntry {
    group: String,
    time: f64,
    particles: usize,
    fields: Vec<FieldEntry>,
    /// Rigid bodies of the frame (`rigid/…` datasets): count and numeric fields.
    bodies: Option<(usize, Vec<FieldEntry>)>,
    /// In 1D, the points as (x, 0, 0), row-major [N, 3], for the side file.
    xyz: Option<Vec<f64>>,
}

/// Keeps `snapshots.xdmf` (and its side file) in step with a [`super::snapshot::SnapshotWriter`].
#[derive(Debug)]
pub struct XdmfWriter {
    path: PathBuf,
    h5_name: String,
    side_path: PathBuf,
    dimension: usize,
    frames: Vec<FrameEntry>,
    counts: Vec<usize>,
}

/// Name of the side file holding vertex lists and zero coordinates.
const SIDE: &str = "snapshots.xdmf.h5";

impl XdmfWriter {
    /// An index `dir/snapshots.xdmf` of the snapshot file `dir/{h5_name}` (a name relative to
    /// the XDMF file, as readers resolve it). Nothing is written before the first push.
    pub fn new(dir: &Path, h5_name: &str, dimension: usize) -> Self {
        XdmfWriter {
            path: dir.join("snapshots.xdmf"),
            h5_name: h5_name.to_string(),
            side_path: dir.join(SIDE),
            dimension,
            frames: Vec::new(),
            counts: Vec::new(),
        }
    }

    /// The XDMF file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Records `frame` as the next output group (push it after the snapshot writer did) and
    /// atomically rewrites the index. The frame must hold `position` of shape [N, D].
    pub fn push(&mut self, frame: &Frame) -> Result<(), IoError> {
        let entry = self.entry(frame)?;
        self.commit(entry)
    }

    /// What the index will record of `frame` as the next group: names, types and shapes only.
    /// Taken before the frame is handed to the snapshot writer, committed after it.
    pub fn entry(&self, frame: &Frame) -> Result<FrameEntry, IoError> {
        let particles = match frame.field("position").map(FieldData::shape) {
            Some(s) if s.len() == 2 && s[1] == self.dimension => s[0],
            other => {
                return Err(IoError::Invalid {
                    path: self.path.clone(),
                    reason: format!(
                        "a frame needs `position` of shape [N, {}], found {other:?}",
                        self.dimension
                    ),
                })
            }
        };
        // Particle datasets only: sub-group fields (`rigid/…`) get the bodies' own grid.
        let fields = frame
            .fields
            .iter()
            .filter(|(name, f)| !name.contains('/') && !matches!(f, FieldData::Str(_)))
            .map(|(name, f)| FieldEntry {
                name: name.clone(),
                number: NumberType::of(f),
                shape: f.shape(),
            })
            .collect();
        // Rigid bodies: a grid of their centres of mass, numeric `rigid/…` rows as attributes.
        let bodies = match frame.field("rigid/center_of_mass").map(FieldData::shape) {
            Some(s) if s.len() == 2 && s[1] == 3 => {
                let rows = frame
                    .fields
                    .iter()
                    .filter(|(name, f)| {
                        name.starts_with("rigid/")
                            && !matches!(f, FieldData::Str(_))
                            && f.shape().first() == Some(&s[0])
                    })
                    .map(|(name, f)| FieldEntry {
                        name: name.clone(),
                        number: NumberType::of(f),
                        shape: f.shape(),
                    })
                    .collect();
                Some((s[0], rows))
            }
            _ => None,
        };
        let xyz = match frame.field("position") {
            Some(FieldData::F64 { data, .. }) if self.dimension == 1 => {
                Some(data.iter().flat_map(|&x| [x, 0.0, 0.0]).collect())
            }
            _ => None,
        };
        Ok(FrameEntry {
            group: group_name(self.frames.len()),
            time: frame.time,
            particles,
            fields,
            bodies,
            xyz,
        })
    }

    /// Adds an [`entry`](Self::entry) and rewrites the index (and, for a new particle count,
    /// the side file); on error the index keeps its previous frames.
    pub fn commit(&mut self, entry: FrameEntry) -> Result<(), IoError> {
        let mut counts = self.counts.clone();
        for n in std::iter::once(entry.particles).chain(entry.bodies.as_ref().map(|b| b.0)) {
            if !counts.contains(&n) {
                counts.push(n);
            }
        }
        let new_points = entry.xyz.is_some();
        self.frames.push(entry);
        if counts != self.counts || new_points {
            if let Err(e) = write_side(&self.side_path, &counts, &self.frames) {
                self.frames.pop();
                return Err(e);
            }
            self.counts = counts;
        }
        let xml = self.render();
        if let Err(e) = atomic::write_atomic(&self.path, xml.as_bytes()) {
            self.frames.pop();
            return Err(e);
        }
        Ok(())
    }

    /// The XML text of the index for the frames recorded so far.
    pub fn render(&self) -> String {
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\" encoding=\"utf-8\"?>\n");
        s.push_str("<Xdmf xmlns:xi=\"http://www.w3.org/2001/XInclude\" Version=\"3.0\">\n");
        s.push_str("  <Domain>\n");
        s.push_str(
            "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
        );
        for f in &self.frames {
            self.render_frame(&mut s, f);
        }
        s.push_str("    </Grid>\n");
        if self.frames.iter().any(|f| f.bodies.is_some()) {
            s.push_str(
                "    <Grid Name=\"rigid_bodies\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
            );
            for f in &self.frames {
                self.render_bodies(&mut s, f);
            }
            s.push_str("    </Grid>\n");
        }
        s.push_str("  </Domain>\n</Xdmf>\n");
        s
    }

    /// The bodies of one frame as points at their centres of mass.
    fn render_bodies(&self, s: &mut String, f: &FrameEntry) {
        let Some((n, rows)) = &f.bodies else { return };
        let n = *n;
        let h5 = xml_escape(&self.h5_name);
        let at = |name: &str| format!("{h5}:/output/{}/{}", f.group, xml_escape(name));
        let _ = writeln!(s, "      <Grid Name=\"{}\" GridType=\"Uniform\">", f.group);
        let _ = writeln!(s, "        <Time Value=\"{:e}\"/>", f.time);
        let _ = writeln!(
            s,
            "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{n}\" NodesPerElement=\"1\">"
        );
        data_item(
            s,
            NumberType::U64,
            &[n, 1],
            &format!("{SIDE}:/polyvertex_{n}"),
        );
        s.push_str("        </Topology>\n        <Geometry GeometryType=\"XYZ\">\n");
        data_item(s, NumberType::F64, &[n, 3], &at("rigid/center_of_mass"));
        s.push_str("        </Geometry>\n");
        for field in rows {
            let name = field.name.trim_start_matches("rigid/");
            let _ = writeln!(
                s,
                "        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">",
                xml_escape(name),
                attribute_type(&field.shape)
            );
            data_item(s, field.number, &field.shape, &at(&field.name));
            s.push_str("        </Attribute>\n");
        }
        s.push_str("      </Grid>\n");
    }

    fn render_frame(&self, s: &mut String, f: &FrameEntry) {
        let n = f.particles;
        let h5 = xml_escape(&self.h5_name);
        let at = |name: &str| format!("{h5}:/output/{}/{}", f.group, xml_escape(name));
        let _ = writeln!(s, "      <Grid Name=\"{}\" GridType=\"Uniform\">", f.group);
        let _ = writeln!(s, "        <Time Value=\"{:e}\"/>", f.time);
        let _ = writeln!(
            s,
            "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{n}\" NodesPerElement=\"1\">"
        );
        data_item(
            s,
            NumberType::U64,
            &[n, 1],
            &format!("{SIDE}:/polyvertex_{n}"),
        );
        s.push_str("        </Topology>\n");
        let d = self.dimension;
        if d == 1 {
            // (x, 0, 0) from the side file: see the module comment.
            s.push_str("        <Geometry GeometryType=\"XYZ\">\n");
            let target = format!("{SIDE}:/xyz_{}", f.group);
            data_item(s, NumberType::F64, &[n, 3], &target);
        } else {
            let kind = if d == 2 { "XY" } else { "XYZ" };
            let _ = writeln!(s, "        <Geometry GeometryType=\"{kind}\">");
            data_item(s, NumberType::F64, &[n, d], &at("position"));
        }
        s.push_str("        </Geometry>\n");
        for field in &f.fields {
            let _ = writeln!(
                s,
                "        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">",
                xml_escape(&field.name),
                attribute_type(&field.shape)
            );
            data_item(s, field.number, &field.shape, &at(&field.name));
            s.push_str("        </Attribute>\n");
        }
        s.push_str("      </Grid>\n");
    }
}

/// XDMF attribute type by shape: one value per particle is a Scalar, a row a Vector, a 3×3
/// block a Tensor, anything else a Matrix.
pub fn attribute_type(shape: &[usize]) -> &'static str {
    match shape {
        [_] => "Scalar",
        [_, _] => "Vector",
        [_, 3, 3] => "Tensor",
        _ => "Matrix",
    }
}

/// One HDF DataItem line.
fn data_item(s: &mut String, number: NumberType, shape: &[usize], target: &str) {
    let (kind, precision) = number.xdmf();
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let _ = writeln!(
        s,
        "          <DataItem Format=\"HDF\" NumberType=\"{kind}\" Precision=\"{precision}\" Dimensions=\"{}\">{target}</DataItem>",
        dims.join(" ")
    );
}

/// Escapes the five XML special characters (field and file names are user-chosen).
fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// Writes the side file: `polyvertex_N` = 0 … N−1 ([N, 1] u64) for every particle count seen,
/// and in 1D `xyz_<group>` ([N, 3] f64) for every frame.
fn write_side(path: &Path, counts: &[usize], frames: &[FrameEntry]) -> Result<(), IoError> {
    let mut b = FileBuilder::new();
    for &n in counts {
        let ids: Vec<u64> = (0..n as u64).collect();
        b.create_dataset(&format!("polyvertex_{n}"))
            .with_u64_data(&ids)
            .with_shape(&[n as u64, 1]);
    }
    for f in frames {
        if let Some(xyz) = &f.xyz {
            b.create_dataset(&format!("xyz_{}", f.group))
                .with_f64_data(xyz)
                .with_shape(&[f.particles as u64, 3]);
        }
    }
    let bytes = b.finish().map_err(|e| IoError::Hdf5 {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })?;
    atomic::write_atomic(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(n: usize, d: usize, t: f64) -> Frame {
        Frame {
            time: t,
            step: 0,
            fields: vec![
                ("id".into(), FieldData::U64((0..n as u64).collect())),
                (
                    "position".into(),
                    FieldData::F64 {
                        data: vec![0.0; n * d],
                        shape: vec![n, d],
                    },
                ),
                (
                    "stress".into(),
                    FieldData::F64 {
                        data: vec![0.0; n * 9],
                        shape: vec![n, 3, 3],
                    },
                ),
                ("fragment".into(), FieldData::I64(vec![-1; n])),
            ],
        }
    }

    #[test]
    fn index_lists_every_field_with_type_and_shape() {
        let dir = std::env::temp_dir().join(format!("breakup-xdmf-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut w = XdmfWriter::new(&dir, "snapshots.h5", 3);
        w.push(&frame(4, 3, 0.0)).unwrap();
        w.push(&frame(4, 3, 2e-6)).unwrap();
        let xml = std::fs::read_to_string(w.path()).unwrap();
        assert!(xml.contains("<Time Value=\"2e-6\"/>"), "{xml}");
        assert!(xml.contains("GeometryType=\"XYZ\""));
        assert!(xml.contains("snapshots.h5:/output/000001/stress"));
        assert!(xml.contains("AttributeType=\"Tensor\""));
        assert!(xml.contains("NumberType=\"Int\" Precision=\"8\" Dimensions=\"4\">snapshots.h5:/output/000000/fragment"));
        assert!(xml.contains(
            "NumberType=\"UInt\" Precision=\"8\" Dimensions=\"4\">snapshots.h5:/output/000000/id"
        ));
        assert!(w.push(&frame(4, 2, 1.0)).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
