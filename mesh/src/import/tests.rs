//! Reader and writer checks: node orders against reference elements, round trips of the
//! built-in meshes, named sets, clear errors on bad input, and fuzzing.

use super::write::{to_inp, to_msh};
use super::*;
use crate::shape::{HEX20_NODES, QUAD8_NODES, TET10_NODES, TRI6_NODES};
use crate::strip::{strip, Divisions, StripSpec};
use proptest::prelude::*;

fn data(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// brakefe reference coordinates of node k of a kind (z = 0 in 2D).
fn reference(kind: CellKind, k: usize) -> [f64; 3] {
    match kind {
        CellKind::Tri6 => [TRI6_NODES[k][0], TRI6_NODES[k][1], 0.0],
        CellKind::Quad8 => [QUAD8_NODES[k][0], QUAD8_NODES[k][1], 0.0],
        CellKind::Tet10 => TET10_NODES[k],
        CellKind::Hex20 => HEX20_NODES[k],
    }
}

/// The hand-written files hold one element at the format's reference coordinates: after
/// conversion, node k of the cell sits at brakefe's reference node k, coordinate by
/// coordinate.
#[test]
fn node_order_matches_the_reference_elements() {
    for (file, kind, shift) in [
        ("gmsh_reference_tri6.msh", CellKind::Tri6, 0.0),
        ("gmsh_reference_quad8.msh", CellKind::Quad8, 0.0),
        ("gmsh_reference_tet10.msh", CellKind::Tet10, 0.0),
        ("gmsh_reference_hex20.msh", CellKind::Hex20, 0.0),
        ("abaqus_reference_dc2d6.inp", CellKind::Tri6, 0.0),
        ("abaqus_reference_cax8.inp", CellKind::Quad8, 2.0),
        ("abaqus_reference_c3d10.inp", CellKind::Tet10, 0.0),
        ("abaqus_reference_c3d20r.inp", CellKind::Hex20, 0.0),
    ] {
        let m = read_mesh(&data(file)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(m.mesh.kind, kind, "{file}");
        assert_eq!(m.mesh.num_cells(), 1);
        for (k, &p) in m.mesh.cell(0).iter().enumerate() {
            let mut want = reference(kind, k);
            want[0] += shift;
            assert_eq!(
                m.mesh.coords[p], want,
                "{file}: node {k} (file id {})",
                m.node_ids[p]
            );
        }
        // the face set: one face of the cell, stored in the cell's outward order
        let (name, cells) = if file.ends_with(".msh") {
            ("side", "body")
        } else {
            ("Side", "Body")
        };
        assert_eq!(m.cell_sets[cells], vec![0], "{file}");
        let fs = &m.mesh.face_sets[name];
        assert_eq!(fs.len(m.mesh.face_kind()), 1, "{file}");
        let local = crate::shape::cell_faces(kind);
        let cell = m.mesh.cell(0);
        assert!(
            local
                .iter()
                .any(|f| f.iter().map(|&l| cell[l]).eq(fs.nodes.iter().copied())),
            "{file}: face {:?} is not a cell face in outward order",
            fs.nodes
        );
        assert!(m.mesh.node_sets.contains_key(name));
    }
}

/// Gmsh faces of the reference files lie on y = 0 (tet, hex) or on the first edge
/// (2D): checks the face matching with converted mid-side nodes.
#[test]
fn gmsh_faces_match_cell_faces_with_their_mid_sides() {
    let m = read_mesh(&data("gmsh_reference_tet10.msh")).unwrap();
    let f = &m.mesh.face_sets["side"].nodes;
    assert!(f.iter().all(|&p| m.mesh.coords[p][1] == 0.0), "{f:?}");
    let m = read_mesh(&data("gmsh_reference_hex20.msh")).unwrap();
    let f = &m.mesh.face_sets["side"].nodes;
    assert!(f.iter().all(|&p| m.mesh.coords[p][1] == -1.0), "{f:?}");
    assert_eq!(m.mesh.node_sets["side"].len(), 8);
    assert_eq!(m.mesh.node_sets["body"].len(), 20);
}

fn small_strip() -> Mesh {
    strip(&StripSpec {
        r_inner: 0.04,
        r_outer: 0.125,
        half_thickness: 0.003,
        radial: Divisions::Count(9),
        axial: Divisions::Count(3),
        pad_band: Some((0.0425, 0.0675)),
        axial_grading: 1.0,
    })
    .unwrap()
}

fn small_sector() -> Mesh {
    let mut s = crate::sector::SectorSpec::seed_default();
    s.size = 0.008;
    s.layers = 1;
    crate::sector::sector(&s).unwrap().0
}

/// Face sets as multisets of faces with their node order (exactly as stored).
fn assert_same(a: &Mesh, b: &ImportedMesh, what: &str, cells: &BTreeMap<String, Vec<usize>>) {
    assert_eq!(a.kind, b.mesh.kind, "{what}");
    assert_eq!(a.coords, b.mesh.coords, "{what}: coordinates");
    assert_eq!(a.cells, b.mesh.cells, "{what}: connectivity");
    assert_eq!(a.node_sets, b.mesh.node_sets, "{what}: node sets");
    assert_eq!(a.face_sets, b.mesh.face_sets, "{what}: face sets");
    assert_eq!(cells, &b.cell_sets, "{what}: cell sets");
}

/// The strip and the sector written to .msh (ASCII and binary) and .inp and read back
/// are the same meshes: coordinates (bit for bit), connectivity, node, face and cell sets.
#[test]
fn builtin_meshes_round_trip_through_msh_and_inp() {
    for (name, mut mesh) in [("strip", small_strip()), ("sector", small_sector())] {
        // an overlapping pair of cell sets exercises the entity classes; in Gmsh a cell
        // set is also the node set of its cells' nodes
        let n = mesh.num_cells();
        let mut cells = BTreeMap::new();
        cells.insert("first_half".to_string(), (0..n / 2).collect::<Vec<_>>());
        cells.insert(
            "every_third".to_string(),
            (0..n).step_by(3).collect::<Vec<_>>(),
        );
        for (set, list) in &cells {
            let mut v: Vec<usize> = list.iter().flat_map(|&e| mesh.cell(e).to_vec()).collect();
            v.sort_unstable();
            v.dedup();
            mesh.node_sets.insert(set.clone(), v);
        }
        for binary in [false, true] {
            let bytes = to_msh(&mesh, &cells, binary);
            let back = gmsh::parse("test.msh", &bytes).unwrap_or_else(|e| panic!("{e}"));
            assert_same(&mesh, &back, &format!("{name} msh binary={binary}"), &cells);
        }
        let text = to_inp(&mesh, &cells).unwrap();
        let back = inp::parse("test.inp", text.as_bytes()).unwrap_or_else(|e| panic!("{e}"));
        assert_same(&mesh, &back, &format!("{name} inp"), &cells);
    }
    for kind in [CellKind::Tri6, CellKind::Tet10] {
        let nz = if kind.dim() == 3 { 2 } else { 0 };
        let mesh =
            crate::simplex::block(kind, [3, 2, nz], [1.0, 0.0, 0.0], [2.0, 1.0, 0.5]).unwrap();
        let cells = BTreeMap::new();
        for binary in [false, true] {
            let back = gmsh::parse("t.msh", &to_msh(&mesh, &cells, binary)).unwrap();
            assert_same(&mesh, &back, &format!("{kind:?} msh"), &cells);
        }
        let back = inp::parse("t.inp", to_inp(&mesh, &cells).unwrap().as_bytes()).unwrap();
        assert_same(&mesh, &back, &format!("{kind:?} inp"), &cells);
    }
}

fn msh_err(text: &str) -> String {
    gmsh::parse("bad.msh", text.as_bytes())
        .unwrap_err()
        .to_string()
}

fn inp_err(text: &str) -> String {
    inp::parse("bad.inp", text.as_bytes())
        .unwrap_err()
        .to_string()
}

fn reference_text(name: &str) -> String {
    std::fs::read_to_string(data(name)).unwrap()
}

#[test]
fn bad_msh_input_names_the_file_and_line() {
    let good = reference_text("gmsh_reference_tet10.msh");
    // truncated in the middle of the nodes
    let cut = &good[..good.find("$EndNodes").unwrap() - 20];
    let e = msh_err(cut);
    assert!(
        e.starts_with("bad.msh: line ") && e.contains("truncated"),
        "{e}"
    );
    // unknown and first-order element types
    let e = msh_err(&good.replace("3 1 11 1", "3 1 4 1"));
    assert!(
        e.contains("bad.msh: line 42") && e.contains("type 4 (4-node tetrahedron)"),
        "{e}"
    );
    let e = msh_err(&good.replace("3 1 11 1", "3 1 99 1"));
    assert!(e.contains("type 99 (unknown)"), "{e}");
    // a node referenced but not defined
    let e = msh_err(&good.replace("1 109 100 121", "1 109 100 999"));
    assert!(
        e.contains("element 1 uses node 999, which is not defined"),
        "{e}"
    );
    // duplicate node id
    let e = msh_err(&good.replace("\n103\n", "\n100\n"));
    assert!(e.contains("node 100") && e.contains("defined twice"), "{e}");
    // duplicate element id (the face and the cell both 1: faces have their own ids, so
    // make two cells)
    let two = good.replace("2 2 1 2\n", "2 3 1 3\n").replace(
        "3 1 11 1\n1 109",
        "3 1 11 2\n1 109 100 121 112 103 124 115 106 127 118\n1 109",
    );
    let e = msh_err(&two);
    assert!(
        e.contains("element 1") && e.contains("defined twice"),
        "{e}"
    );
    // inverted: swap two corners
    let e = msh_err(&good.replace("1 109 100 121 112", "1 100 109 121 112"));
    assert!(e.contains("element 1 is inverted"), "{e}");
    // non-UTF-8 physical name
    let mut bytes = good.clone().into_bytes();
    let at = good.find("\"body\"").unwrap() + 2;
    bytes[at] = 0xff;
    let e = gmsh::parse("bad.msh", &bytes).unwrap_err().to_string();
    assert!(e.contains("bad.msh: line 6") && e.contains("UTF-8"), "{e}");
    // version 2.2
    let e = msh_err(&good.replace("4.1 0 8", "2.2 0 8"));
    assert!(e.contains("line 2") && e.contains("version 2.2"), "{e}");
    // a face element that is not a cell face
    let e = msh_err(&good.replace("2 109 100 112 103 118 106", "2 109 100 121 103 118 106"));
    assert!(e.contains("not a face of any Tet10 cell"), "{e}");
    assert!(msh_err("").contains("empty file"));
    assert!(msh_err("hello\n").contains("expected a section header"));
}

#[test]
fn unnamed_groups_are_group_n() {
    let good = reference_text("gmsh_reference_tri6.msh");
    let text = good.replace("2\n2 5 \"body\"\n1 9 \"side\"\n", "1\n2 5 \"body\"\n");
    let m = gmsh::parse("t.msh", text.as_bytes()).unwrap();
    assert!(
        m.mesh.face_sets.contains_key("group_9"),
        "{:?}",
        m.mesh.face_sets.keys()
    );
    assert!(m.cell_sets.contains_key("body"));
}

#[test]
fn bad_inp_input_names_the_file_and_line() {
    let good = reference_text("abaqus_reference_c3d10.inp");
    let e = inp_err(&format!("{good}*MATERIAL, NAME=steel\n"));
    assert!(
        e.contains("bad.inp: line 23") && e.contains("*MATERIAL is not supported"),
        "{e}"
    );
    let e = inp_err(&good.replace("TYPE=C3D10", "TYPE=C3D4"));
    assert!(e.contains("element type C3D4 is not supported"), "{e}");
    let e = inp_err(&good.replace("7, 22, 10,", "7, 22, 999,"));
    assert!(e.contains("element 7 uses node 999"), "{e}");
    let e = inp_err(&good.replace("\n14, ", "\n10, "));
    assert!(e.contains("node 10") && e.contains("defined twice"), "{e}");
    let e = inp_err(&good.replace("7, 22, 10,", "7, 10, 22,"));
    assert!(e.contains("inverted"), "{e}");
    let cut = &good[..good.find("*ELSET").unwrap() - 8];
    let e = inp_err(cut);
    assert!(e.contains("line 16") && e.contains("truncated"), "{e}");
    let e = inp_err(&good.replace("gen, S1", "gen, S7"));
    assert!(e.contains("S<k>"), "{e}");
    let e = inp_err(&good.replace("gen, S1", "gen, S5"));
    assert!(e.contains("S5 does not exist"), "{e}");
    let e = inp_err(&good.replace("gen, S1", "nope, S1"));
    assert!(e.contains("`nope` is neither"), "{e}");
    let mut bytes = good.clone().into_bytes();
    bytes[good.find("Body").unwrap()] = 0xC3;
    let e = inp::parse("bad.inp", &bytes).unwrap_err().to_string();
    assert!(e.contains("line 15") && e.contains("UTF-8"), "{e}");
    let e = inp_err(&good.replace(
        "*ELSET, ELSET=gen, GENERATE\n7, 7, 1",
        "*ELSET, ELSET=gen, GENERATE\n7, 3, 1",
    ));
    assert!(e.contains("first ≤ last"), "{e}");
}

fn fuzz_inputs() -> Vec<Vec<u8>> {
    let mut v: Vec<Vec<u8>> = [
        "gmsh_reference_tet10.msh",
        "gmsh_reference_hex20.msh",
        "gmsh_reference_tri6.msh",
        "abaqus_reference_c3d20r.inp",
        "abaqus_reference_cax8.inp",
    ]
    .iter()
    .map(|f| std::fs::read(data(f)).unwrap())
    .collect();
    let b = crate::simplex::block(CellKind::Tet10, [1, 1, 1], [0.0; 3], [1.0; 3]).unwrap();
    v.push(to_msh(&b, &BTreeMap::new(), true));
    v
}

/// A mutation of a valid file: truncate, overwrite bytes, insert bytes, or duplicate a
/// slice.
fn mutate(src: &[u8], op: u8, a: usize, b: usize, bytes: &[u8]) -> Vec<u8> {
    let n = src.len().max(1);
    let (i, j) = (a % n, b % n);
    let mut v = src.to_vec();
    match op % 4 {
        0 => v.truncate(i),
        1 => {
            for (k, &x) in bytes.iter().enumerate() {
                if i + k < v.len() {
                    v[i + k] = x;
                }
            }
        }
        2 => {
            let tail = v.split_off(i.min(v.len()));
            v.extend_from_slice(bytes);
            v.extend(tail);
        }
        _ => {
            let (lo, hi) = (i.min(j), i.max(j));
            let piece = v[lo..hi.min(lo + 64)].to_vec();
            v.splice(lo..lo, piece);
        }
    }
    v
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, ..ProptestConfig::default() })]

    /// Mutated Gmsh (ASCII and binary) and Abaqus files never panic: the readers return
    /// a mesh or an error naming the file.
    #[test]
    fn readers_never_panic_on_mutated_files(
        which in 0usize..6,
        op in any::<u8>(),
        a in any::<usize>(),
        b in any::<usize>(),
        bytes in proptest::collection::vec(any::<u8>(), 1..12),
    ) {
        let inputs = fuzz_inputs();
        let src = &inputs[which % inputs.len()];
        let v = mutate(src, op, a, b, &bytes);
        for r in [gmsh::parse("f.msh", &v), inp::parse("f.inp", &v)] {
            if let Err(e) = r {
                let s = e.to_string();
                prop_assert!(s.starts_with("f.msh: ") || s.starts_with("f.inp: "), "{}", s);
            }
        }
    }

    /// Random bytes and random numeric garbage in the data sections never panic.
    #[test]
    fn readers_never_panic_on_garbage(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let mut msh = b"$MeshFormat\n4.1 1 8\n".to_vec();
        msh.extend_from_slice(&1i32.to_le_bytes());
        msh.extend_from_slice(b"\n$EndMeshFormat\n$Nodes\n");
        msh.extend_from_slice(&bytes);
        let _ = gmsh::parse("g.msh", &msh);
        let _ = gmsh::parse("g.msh", &bytes);
        let mut inp = b"*NODE\n".to_vec();
        inp.extend_from_slice(&bytes);
        let _ = inp::parse("g.inp", &inp);
    }
}
