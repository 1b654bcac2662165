// Read a FOLD file with the FOLD reference library (npm "fold") and check every frame:
// the fold angles computed from the frame's own coordinates (after FOLD inheritance from its
// parent frame) against the frame's edges_foldAngle. Prints one JSON object.
//   node fold_frames.js FILE.fold     (with NODE_PATH pointing at a node_modules holding fold)
const FOLD = require("fold");
const fs = require("fs");
const f = JSON.parse(fs.readFileSync(process.argv[2], "utf8"));

// FOLD spec: frame 0 is the file's own frame; frame k > 0 is file_frames[k-1], which with
// frame_inherit takes every property of its frame_parent that it does not set itself.
function frame(i) {
  if (i === 0) {
    const key = {};
    for (const k in f) if (k !== "file_frames") key[k] = f[k];
    return key;
  }
  const fr = f.file_frames[i - 1];
  const base = fr.frame_inherit ? frame(fr.frame_parent === undefined ? 0 : fr.frame_parent) : {};
  return Object.assign({}, base, fr);
}

const G = FOLD.geom;
const nframes = 1 + (f.file_frames ? f.file_frames.length : 0);
let worst = 0;
let checked = 0;
for (let i = 1; i < nframes; i++) {
  const g = frame(i);
  const X = g.vertices_coords.map((p) => (p.length === 2 ? [p[0], p[1], 0] : p));
  // Each edge's left face (a -> b consecutive in the face's cycle) and right face.
  const left = new Map(), right = new Map();
  g.faces_vertices.forEach((fv, fi) => {
    fv.forEach((a, j) => {
      const b = fv[(j + 1) % fv.length];
      left.set(a + "," + b, fi);
      right.set(b + "," + a, fi);
    });
  });
  const normal = (fi) => G.polygonNormal(g.faces_vertices[fi].map((v) => X[v]));
  g.edges_vertices.forEach(([a, b], e) => {
    let f1 = left.get(a + "," + b), f2 = right.get(a + "," + b);
    if (f1 === undefined || f2 === undefined) return; // boundary
    const n1 = normal(f1), n2 = normal(f2);
    const ed = G.unit(G.sub(X[b], X[a]));
    // FOLD sign: valley > 0, seen from the side the faces' normals point to.
    const angle = (Math.atan2(G.dot(G.cross(n2, n1), ed), G.dot(n1, n2)) * 180) / Math.PI;
    worst = Math.max(worst, Math.abs(angle - g.edges_foldAngle[e]));
    checked++;
  });
}
console.log(
  JSON.stringify({
    frames: nframes - 1,
    checked: checked,
    max_error_deg: worst,
    mountain: FOLD.filter.mountainEdges(f).length,
    valley: FOLD.filter.valleyEdges(f).length,
    boundary: FOLD.filter.boundaryEdges(f).length,
  })
);
