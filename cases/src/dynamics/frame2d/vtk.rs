//! VTK output of a frame: beams and spring–dampers as line cells (`VTK_LINE`), point
//! masses as vertex cells (`VTK_VERTEX`), nodal displacement and rotation (or a mode
//! shape) as point data, `element_id` and `element_type` as `Int32` cell data.

use dynamics::{ElementKind, Frame, Vector};
use output::{CellType, Cells, Field, FieldData, SeriesStep, VtuOptions};
use std::path::Path;

/// `element_type` of a beam cell.
pub const BEAM: i32 = 0;
/// `element_type` of a spring–damper cell.
pub const SPRING_DAMPER: i32 = 1;
/// `element_type` of a point-mass cell.
pub const MASS: i32 = 2;

/// Units of the frame arrays. Mode shapes are mass-normalised (φᵀMφ = 1 with M in kg and
/// kg m²), so their translations are in kg^-1/2 and their rotations in rad m^-1 kg^-1/2.
const UNITS: &[(&str, &str)] = &[
    ("TimeValue", "s"),
    ("displacement", "m"),
    ("ROTZ", "rad"),
    ("mode_shape", "kg^-1/2"),
    ("mode_rotation", "rad m^-1 kg^-1/2"),
    ("frequency_hz", "Hz"),
    ("element_id", "1"),
    ("element_type", "1"),
];

/// The grid of a frame: points (x, y, 0), the line and vertex connectivities, and per cell
/// (lines first, then vertices) the element id and [`BEAM`]/[`SPRING_DAMPER`]/[`MASS`].
struct FrameGrid {
    points: Vec<[f64; 3]>,
    lines: Vec<usize>,
    vertices: Vec<usize>,
    ids: Vec<i32>,
    kinds: Vec<i32>,
}

impl FrameGrid {
    fn new(frame: &Frame) -> Self {
        let points = frame.nodes().iter().map(|n| [n.x, n.y, 0.0]).collect();
        let (mut lines, mut line_cells) = (Vec::new(), Vec::new());
        let (mut vertices, mut vertex_cells) = (Vec::new(), Vec::new());
        let id = |e: &dynamics::Element| i32::try_from(e.id).unwrap_or(i32::MAX);
        for e in frame.elements() {
            let (nodes, kind) = match &e.kind {
                ElementKind::Beam { nodes, .. } => (nodes, BEAM),
                ElementKind::SpringDamper { nodes, .. } => (nodes, SPRING_DAMPER),
                ElementKind::Mass { node, .. } => {
                    if let Some(p) = frame.node_position(*node) {
                        vertices.push(p);
                        vertex_cells.push((id(e), MASS));
                    }
                    continue;
                }
            };
            // Positions exist for every validated element node; a line whose ends share a
            // point (a zero-length spring) has nothing to draw.
            if let (Some(a), Some(b)) =
                (frame.node_position(nodes[0]), frame.node_position(nodes[1]))
            {
                if a != b {
                    lines.extend([a, b]);
                    line_cells.push((id(e), kind));
                }
            }
        }
        let (ids, kinds) = line_cells.into_iter().chain(vertex_cells).unzip();
        FrameGrid {
            points,
            lines,
            vertices,
            ids,
            kinds,
        }
    }

    fn blocks(&self) -> [Cells<'_>; 2] {
        [
            Cells {
                cell_type: CellType::Line2,
                connectivity: &self.lines,
            },
            Cells {
                cell_type: CellType::Vertex,
                connectivity: &self.vertices,
            },
        ]
    }

    fn cell_data(&self) -> [Field<'_>; 2] {
        [
            Field::Int {
                name: "element_id",
                values: &self.ids,
            },
            Field::Int {
                name: "element_type",
                values: &self.kinds,
            },
        ]
    }
}

/// Per node of a global DOF vector u (ux, uy, θz per node): ([ux, uy, 0], θz).
fn split(frame: &Frame, u: &Vector) -> (Vec<[f64; 3]>, Vec<f64>) {
    (0..frame.nodes().len())
        .map(|i| ([u[3 * i], u[3 * i + 1], 0.0], u[3 * i + 2]))
        .unzip()
}

/// `frame.pvd` over `frame_NNNN.vtu`: `displacement` (m) and `ROTZ` (rad) of each
/// `(time, global DOF vector)`.
pub(super) fn write_frame_series(
    pvd: &Path,
    frame: &Frame,
    states: &[(f64, Vector)],
) -> Result<(), output::OutputError> {
    let grid = FrameGrid::new(frame);
    let fields: Vec<(Vec<[f64; 3]>, Vec<f64>)> =
        states.iter().map(|(_, u)| split(frame, u)).collect();
    let point_data: Vec<[Field; 2]> = fields
        .iter()
        .map(|(d, r)| {
            [
                Field::Vector {
                    name: "displacement",
                    values: d,
                },
                Field::Scalar {
                    name: "ROTZ",
                    values: r,
                },
            ]
        })
        .collect();
    let files: Vec<String> = (0..states.len())
        .map(|k| format!("frame_{k:04}.vtu"))
        .collect();
    let cell_data = grid.cell_data();
    let steps: Vec<SeriesStep> = states
        .iter()
        .zip(&files)
        .zip(&point_data)
        .map(|(((t, _), file), pd)| SeriesStep {
            time: *t,
            file,
            point_data: pd,
            cell_data: &cell_data,
            field_data: &[],
        })
        .collect();
    output::write_series(
        pvd,
        &grid.points,
        &grid.blocks(),
        &steps,
        UNITS,
        &VtuOptions::default(),
    )
}

/// `modes.pvd` over `mode_N.vtu` (N = 1, 2, … in ascending frequency; the `.pvd` time
/// and `TimeValue` of mode N are N): field data `frequency_hz`, point data `mode_shape`
/// (the translations) and `mode_rotation` of each mass-normalised shape.
pub(super) fn write_mode_series(
    pvd: &Path,
    frame: &Frame,
    frequencies_hz: &[f64],
    shapes: &[Vector],
) -> Result<(), output::OutputError> {
    let grid = FrameGrid::new(frame);
    let fields: Vec<(Vec<[f64; 3]>, Vec<f64>)> = shapes.iter().map(|u| split(frame, u)).collect();
    let point_data: Vec<[Field; 2]> = fields
        .iter()
        .map(|(d, r)| {
            [
                Field::Vector {
                    name: "mode_shape",
                    values: d,
                },
                Field::Scalar {
                    name: "mode_rotation",
                    values: r,
                },
            ]
        })
        .collect();
    let freqs: Vec<[f64; 1]> = frequencies_hz.iter().map(|f| [*f]).collect();
    let field_data: Vec<[FieldData; 1]> = freqs
        .iter()
        .map(|f| {
            [FieldData {
                name: "frequency_hz",
                values: f,
            }]
        })
        .collect();
    let files: Vec<String> = (1..=shapes.len())
        .map(|n| format!("mode_{n}.vtu"))
        .collect();
    let cell_data = grid.cell_data();
    let steps: Vec<SeriesStep> = files
        .iter()
        .zip(&point_data)
        .zip(&field_data)
        .enumerate()
        .map(|(j, ((file, pd), fd))| SeriesStep {
            time: (j + 1) as f64,
            file,
            point_data: pd,
            cell_data: &cell_data,
            field_data: fd,
        })
        .collect();
    output::write_series(
        pvd,
        &grid.points,
        &grid.blocks(),
        &steps,
        UNITS,
        &VtuOptions::default(),
    )
}
