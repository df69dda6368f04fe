"""Write the hand-made single-element reference files of the node-order tests.

Each file holds one second-order element whose node coordinates are the reference
coordinates of that node in the file format's own numbering, with scrambled, sparse ids:

- Gmsh 4.1 (`gmsh_reference_*.msh`): the reference coordinates of the Gmsh reference
  manual ("Node ordering"; also `gmsh.model.mesh.getElementProperties`), plus one face
  element (a Gmsh face of the cell, in Gmsh order) in a physical group "side".
- Abaqus (`abaqus_reference_*.inp`): the node numbering of the Abaqus element library
  (corners, then mid-sides), with an `*ELSET, GENERATE`, an `*NSET` and a `*SURFACE`.

The reader converts to brakefe's (VTK) order; mesh/src/import/tests.rs checks every node's
coordinates against brakefe's reference nodes. Run: python3 make_reference_files.py
"""

GMSH = {
    9: ("tri6", 2, [(0, 0), (1, 0), (0, 1), (.5, 0), (.5, .5), (0, .5)]),
    16: ("quad8", 2, [(-1, -1), (1, -1), (1, 1), (-1, 1), (0, -1), (1, 0), (0, 1), (-1, 0)]),
    11: ("tet10", 3, [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (.5, 0, 0), (.5, .5, 0),
                      (0, .5, 0), (0, 0, .5), (0, .5, .5), (.5, 0, .5)]),
    17: ("hex20", 3, [(-1, -1, -1), (1, -1, -1), (1, 1, -1), (-1, 1, -1), (-1, -1, 1),
                      (1, -1, 1), (1, 1, 1), (-1, 1, 1), (0, -1, -1), (-1, 0, -1), (-1, -1, 0),
                      (1, 0, -1), (1, -1, 0), (0, 1, -1), (1, 1, 0), (-1, 1, 0), (0, -1, 1),
                      (-1, 0, 1), (1, 0, 1), (0, 1, 1)]),
}
# a face of each cell in Gmsh numbering: (Gmsh face type, cell-local nodes in face order)
GMSH_FACE = {9: (8, [0, 1, 3]), 16: (8, [0, 1, 4]), 11: (9, [0, 1, 3, 4, 9, 7]),
             17: (16, [0, 1, 5, 4, 8, 12, 16, 10])}

ABAQUS = {
    "C3D10": [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (.5, 0, 0), (.5, .5, 0), (0, .5, 0),
              (0, 0, .5), (.5, 0, .5), (0, .5, .5)],
    "C3D20R": [(-1, -1, -1), (1, -1, -1), (1, 1, -1), (-1, 1, -1), (-1, -1, 1), (1, -1, 1),
               (1, 1, 1), (-1, 1, 1), (0, -1, -1), (1, 0, -1), (0, 1, -1), (-1, 0, -1),
               (0, -1, 1), (1, 0, 1), (0, 1, 1), (-1, 0, 1), (-1, -1, 0), (1, -1, 0),
               (1, 1, 0), (-1, 1, 0)],
    "CAX8": [(-1, -1), (1, -1), (1, 1), (-1, 1), (0, -1), (1, 0), (0, 1), (-1, 0)],
    "DC2D6": [(0, 0), (1, 0), (0, 1), (.5, 0), (.5, .5), (0, .5)],
}


def scrambled(n, base, step):
    # 7 is coprime to 6, 8, 10 and 20: a permutation of the storage positions
    return [base + ((7 * k + 3) % n) * step for k in range(n)]


def gmsh_files():
    for t, (name, dim, pts) in GMSH.items():
        n = len(pts)
        tags = scrambled(n, 100, 3)
        cnt = [0, 0, 0, 0]
        cnt[dim] = cnt[dim - 1] = 1
        lines = ["$MeshFormat", "4.1 0 8", "$EndMeshFormat", "$PhysicalNames", "2",
                 f'{dim} 5 "body"', f'{dim - 1} 9 "side"', "$EndPhysicalNames",
                 "$Entities", " ".join(map(str, cnt)),
                 "2 -1 -1 -1 1 1 1 1 9 0", "1 -1 -1 -1 1 1 1 1 5 0", "$EndEntities"]
        order = sorted(range(n), key=lambda k: tags[k])
        lines += ["$Nodes", f"1 {n} {min(tags)} {max(tags)}", f"{dim} 1 0 {n}"]
        lines += [str(tags[k]) for k in order]
        lines += [" ".join(str(float(c)) for c in list(pts[k]) + [0.0] * (3 - dim)) for k in order]
        ft, fn = GMSH_FACE[t]
        lines += ["$EndNodes", "$Elements", "2 2 1 2", f"{dim - 1} 2 {ft} 1",
                  "2 " + " ".join(str(tags[k]) for k in fn), f"{dim} 1 {t} 1",
                  "1 " + " ".join(str(tags[k]) for k in range(n)), "$EndElements"]
        with open(f"gmsh_reference_{name}.msh", "w") as f:
            f.write("\n".join(lines) + "\n")


def abaqus_files():
    for t, pts in ABAQUS.items():
        n = len(pts)
        shift = 2.0 if t == "CAX8" else 0.0  # axisymmetric sections need r > 0
        ids = scrambled(n, 10, 4)
        out = ["*HEADING", "single reference element, ids scrambled", "** a comment line",
               "*NODE, NSET=ALLNODES"]
        for k in sorted(range(n), key=lambda k: ids[k]):
            c = list(pts[k])
            c[0] += shift
            out.append(f"{ids[k]}, " + ", ".join(repr(float(v)) for v in c))
        out.append(f"*ELEMENT, TYPE={t}, ELSET=Body")
        nums = [7] + ids
        out.append(",\n".join(", ".join(map(str, nums[i:i + 16])) for i in range(0, len(nums), 16)))
        out += ["*ELSET, ELSET=gen, GENERATE", "7, 7, 1", "*NSET, NSET=corners",
                ", ".join(str(i) for i in ids[:3]), "*SURFACE, NAME=Side, TYPE=ELEMENT", "gen, S1"]
        with open(f"abaqus_reference_{t.lower()}.inp", "w") as f:
            f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    gmsh_files()
    abaqus_files()
