// Binary STL: triangles, enclosed volume and closedness, for the page and the tests (plain JS, no DOM).

/** Triangles of a binary STL as a Float32Array of 9 numbers each (mm). */
export function stlTriangles(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const count = view.getUint32(80, true);
  if (bytes.byteLength < 84 + 50 * count) throw new Error("truncated binary STL");
  const out = new Float32Array(9 * count);
  for (let t = 0; t < count; t++) {
    const base = 84 + 50 * t + 12;
    for (let k = 0; k < 9; k++) out[9 * t + k] = view.getFloat32(base + 4 * k, true);
  }
  return out;
}

/** Enclosed volume by the divergence theorem, mm^3 (positive for outward winding). */
export function stlVolume(tris) {
  let six = 0;
  for (let i = 0; i < tris.length; i += 9) {
    const [ax, ay, az, bx, by, bz, cx, cy, cz] = tris.subarray(i, i + 9);
    six += ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
  }
  return six / 6;
}

/** Closed and consistently wound: every directed edge has exactly one opposite partner. */
export function stlClosed(tris) {
  const key = (i) => `${tris[i]},${tris[i + 1]},${tris[i + 2]}`;
  const edges = new Map();
  for (let i = 0; i < tris.length; i += 9) {
    const v = [key(i), key(i + 3), key(i + 6)];
    for (let k = 0; k < 3; k++) {
      const e = v[k] + ">" + v[(k + 1) % 3];
      edges.set(e, (edges.get(e) || 0) + 1);
    }
  }
  for (const [e, n] of edges) {
    const [a, b] = e.split(">");
    if (n !== 1 || edges.get(b + ">" + a) !== 1) return false;
  }
  return edges.size > 0;
}
