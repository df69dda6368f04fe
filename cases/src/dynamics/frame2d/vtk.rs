//! VTK output of a frame: beams and spring–dampers as line cells, nodal displacement and
//! rotation as point fields.

use dynamics::{ElementKind, Frame, Vector};

fn frame_cells(frame: &Frame) -> (Vec<[f64; 3]>, Vec<usize>, Vec<f64>, Vec<f64>) {
    let points = frame.nodes().iter().map(|n| [n.x, n.y, 0.0]).collect();
    let mut conn = Vec::new();
    let mut ids = Vec::new();
    let mut kinds = Vec::new();
    for e in frame.elements() {
        let (nodes, kind) = match &e.kind {
            ElementKind::Beam { nodes, .. } => (nodes, 0.0),
            ElementKind::SpringDamper { nodes, .. } => (nodes, 1.0),
            ElementKind::Mass { .. } => continue,
        };
        let (a, b) = (
            frame.node_position(nodes[0]).expect("validated"),
            frame.node_position(nodes[1]).expect("validated"),
        );
        if a != b {
            conn.extend([a, b]);
            ids.push(e.id as f64);
            kinds.push(kind);
        }
    }
    (points, conn, ids, kinds)
}

pub(super) fn write_frame_vtu(
    path: &std::path::Path,
    frame: &Frame,
    u: &Vector,
) -> Result<(), output::OutputError> {
    let (points, conn, ids, kinds) = frame_cells(frame);
    let disp: Vec<[f64; 3]> = (0..frame.nodes().len())
        .map(|i| [u[3 * i], u[3 * i + 1], 0.0])
        .collect();
    let rot: Vec<f64> = (0..frame.nodes().len()).map(|i| u[3 * i + 2]).collect();
    let cells = output::Cells {
        cell_type: output::CellType::Line2,
        connectivity: &conn,
    };
    output::write_vtu(
        path,
        &points,
        &cells,
        &[
            output::Field::Vector {
                name: "displacement",
                values: &disp,
            },
            output::Field::Scalar {
                name: "ROTZ",
                values: &rot,
            },
        ],
        &[
            output::Field::Scalar {
                name: "element_id",
                values: &ids,
            },
            output::Field::Scalar {
                name: "element_type",
                values: &kinds,
            },
        ],
    )
}
