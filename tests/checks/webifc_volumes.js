// Each product's volume as web-ifc (the reader behind most web IFC viewers) meshes it:
// node webifc_volumes.js FILE.ifc OUT.json -> {"GlobalId": m3, ...} in OUT.json (web-ifc
// logs its own errors on stdout). Volumes by the
// divergence theorem over the placed triangles (web-ifc's Y-up turn leaves them as they are).
const fs = require("fs");
const WebIFC = require("web-ifc");

async function main() {
  const api = new WebIFC.IfcAPI();
  await api.Init();
  const model = api.OpenModel(new Uint8Array(fs.readFileSync(process.argv[2])), {
    COORDINATE_TO_ORIGIN: false,
    CIRCLE_SEGMENTS: 128, // curved profiles to 0.04 %, not the 12 segments (5 %) of the default
  });
  const out = {};
  api.StreamAllMeshes(model, (mesh) => {
    const line = api.GetLine(model, mesh.expressID);
    let volume = 0;
    const placed = mesh.geometries;
    for (let i = 0; i < placed.size(); i++) {
      const pg = placed.get(i);
      const geom = api.GetGeometry(model, pg.geometryExpressID);
      const v = api.GetVertexArray(geom.GetVertexData(), geom.GetVertexDataSize());
      const idx = api.GetIndexArray(geom.GetIndexData(), geom.GetIndexDataSize());
      const m = pg.flatTransformation; // column-major 4x4
      const p = (k) => {
        const x = v[6 * k], y = v[6 * k + 1], z = v[6 * k + 2];
        return [
          m[0] * x + m[4] * y + m[8] * z + m[12],
          m[1] * x + m[5] * y + m[9] * z + m[13],
          m[2] * x + m[6] * y + m[10] * z + m[14],
        ];
      };
      for (let t = 0; t < idx.length; t += 3) {
        const a = p(idx[t]), b = p(idx[t + 1]), c = p(idx[t + 2]);
        volume +=
          (a[0] * (b[1] * c[2] - b[2] * c[1]) -
            a[1] * (b[0] * c[2] - b[2] * c[0]) +
            a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
      }
      geom.delete();
    }
    const gid = line.GlobalId ? line.GlobalId.value : String(mesh.expressID);
    out[gid] = (out[gid] || 0) + volume;
  });
  api.CloseModel(model);
  fs.writeFileSync(process.argv[3], JSON.stringify(out));
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
