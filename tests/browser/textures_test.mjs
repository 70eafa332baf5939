// Side by side: three.js in Chromium renders a textured GLB (textures=N) with rockd's preview
// camera and lights, rockd renders its own preview of the same rock, and the two must agree:
// the silhouettes overlap (intersection over union) ≥ 95 % and the mean absolute luminance
// difference inside the rock is < 12 levels. The same rock without textures (one flat PBR colour)
// is measured beside it, to show what the maps add.
//   node tests/browser/textures_test.mjs http://127.0.0.1:PORT OUT_PREFIX [SIZE]   (images SIZE², 512)
import fs from 'node:fs';
import { launchChromium } from './chromium.mjs';

const [base, out, sizeArg] = process.argv.slice(2);
const size = Number(sizeArg || 512);
const fail = (message) => { console.error('FAIL: ' + message); process.exit(1); };

const browser = await launchChromium();
try {
  const page = await browser.newPage({ viewport: { width: 1200, height: 700 } });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  // A blank page of rockd's origin with the gallery's import map.
  await page.route(base + '/side-by-side.html', (route) => route.fulfill({
    contentType: 'text/html',
    body: '<!doctype html><html><head><script type="importmap">{ "imports": { "three": ' +
          '"/vendor/three/build/three.module.js", "three/addons/": "/vendor/three/examples/jsm/" } }</script>' +
          '</head><body style="margin:0;background:#000"></body></html>',
  }));
  await page.goto(base + '/side-by-side.html', { waitUntil: 'load' });

  // `level`: draw the node <name>_LOD<level> instead of the scene (three.js does not read
  // MSFT_lod; the coarser nodes are reachable only through it, so the loader never adds them).
  const compare = (rock, level = null) => page.evaluate(async ({ rock, size, level }) => {
    const THREE = await import('three');
    const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
    const { MeshoptDecoder } = await import('three/addons/libs/meshopt_decoder.module.js');
    // rockd's display transform (shaders/lighting.glsl): a shoulder c / (1 + 0.12 c) before sRGB.
    THREE.ShaderChunk.tonemapping_pars_fragment = THREE.ShaderChunk.tonemapping_pars_fragment.replace(
      'vec3 CustomToneMapping( vec3 color ) { return color; }',
      'vec3 CustomToneMapping( vec3 color ) { return color / ( vec3( 1.0 ) + 0.12 * color ); }');
    const gltf = await new GLTFLoader().setMeshoptDecoder(MeshoptDecoder).loadAsync('/rock?' + rock);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0x1e2228);  // the preview's default background
    if (level !== null) {
      const index = gltf.parser.json.nodes.findIndex((n) => n.name.endsWith('_LOD' + level));
      gltf.scene = await gltf.parser.getDependency('node', index);
    }
    scene.add(gltf.scene);
    scene.updateMatrixWorld(true);
    // The preview's camera (render/src/mesh_renderer.cpp): the bounding sphere about the box
    // centre fits the frame with a margin, through 30°, from yaw 35° and pitch 20°.
    const box = new THREE.Box3().setFromObject(gltf.scene, true);
    const centre = box.getCenter(new THREE.Vector3());
    let radius = 1e-6;
    const v = new THREE.Vector3();
    gltf.scene.traverse((o) => {
      if (!o.isMesh) return;
      const p = o.geometry.attributes.position;
      for (let i = 0; i < p.count; i++) radius = Math.max(radius, v.fromBufferAttribute(p, i).applyMatrix4(o.matrixWorld).distanceTo(centre));
    });
    const deg = Math.PI / 180, distance = radius / Math.sin(15 * deg) * 1.08, yaw = 35 * deg, pitch = 20 * deg;
    const camera = new THREE.PerspectiveCamera(30, 1, Math.max(distance - 1.1 * radius, 1e-3 * distance), distance + 1.1 * radius);
    camera.position.set(centre.x + Math.cos(pitch) * Math.sin(yaw) * distance, centre.y + Math.sin(pitch) * distance,
                        centre.z + Math.cos(pitch) * Math.cos(yaw) * distance);
    camera.lookAt(centre);
    scene.add(camera);
    // The preview's lights (shaders/lighting.glsl): a key light fixed to the camera and a sky/ground
    // hemisphere; three's Lambert divides by π, so the intensities are π.
    const key = new THREE.DirectionalLight(new THREE.Color(1.30, 1.23, 1.12), Math.PI);
    key.position.set(-0.45, 0.7, 0.55);
    camera.add(key, key.target);
    scene.add(new THREE.HemisphereLight(new THREE.Color(0.30, 0.34, 0.40), new THREE.Color(0.10, 0.09, 0.08), Math.PI));
    const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    renderer.setSize(size, size);
    renderer.toneMapping = THREE.CustomToneMapping;
    document.body.appendChild(renderer.domElement);
    renderer.render(scene, camera);

    // The reference: rockd's preview of the rock the maps were baked from (/rock.json names it:
    // the same rock, finer), else of the rock itself.
    const meta = await (await fetch('/rock.json?' + rock)).json();
    const source = meta.atlas && meta.atlas.normal_map_source;
    if (source && !source.preview) throw new Error(rock + ': the rock its maps are baked from has no preview here');
    const reference = source ? new URL(source.preview).search.slice(1)
                             : rock.replace(/&compress=\w+/, '').replace(/&lods=\w+/, '');
    const preview = new Image();
    preview.src = `/rock/preview.png?${reference}&width=${size}&height=${size}`;
    await preview.decode();
    const pixels = (source) => {
      const c = document.createElement('canvas');
      c.width = c.height = size;
      const g = c.getContext('2d');
      g.drawImage(source, 0, 0, size, size);
      return { data: g.getImageData(0, 0, size, size).data, url: c.toDataURL('image/png') };
    };
    const a = pixels(renderer.domElement), b = pixels(preview);
    const bg = [30, 34, 40];
    const isRock = (d, i) => Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 12;
    const luma = (d, i) => 0.2126 * d[i] + 0.7152 * d[i + 1] + 0.0722 * d[i + 2];
    let both = 0, either = 0, sum = 0, lumaA = 0, lumaB = 0;
    for (let i = 0; i < a.data.length; i += 4) {
      const ra = isRock(a.data, i), rb = isRock(b.data, i);
      if (ra || rb) either++;
      if (!(ra && rb)) continue;
      both++;
      sum += Math.abs(luma(a.data, i) - luma(b.data, i));
      lumaA += luma(a.data, i);
      lumaB += luma(b.data, i);
    }
    renderer.domElement.remove();
    renderer.dispose();
    let triangles = 0;
    gltf.scene.traverse((o) => { if (o.isMesh) triangles += o.geometry.index.count / 3; });
    return { iou: both / either, difference: sum / both, threeLuma: lumaA / both, previewLuma: lumaB / both,
             three: a.url, preview: b.url, triangles, reference };
  }, { rock, size, level });

  const save = (name, url) => fs.writeFileSync(`${out}-${name}.png`, Buffer.from(url.split(',')[1], 'base64'));
  const lines = [];
  // The block at 512²: its maps then come from subdivisions 3, whose preview the server draws
  // (at 1024² they come from subdivisions 4, which the parameters' bound puts over --max-triangles).
  for (const [rock, pixels] of [['seed=5&iterations=5&normals=mix&mix=1', 1024],
                                ['preset=block&seed=3&normals=mix&mix=1&material=sandstone', 512]]) {
    const textured = await compare(rock + '&textures=' + pixels);
    const flat = await compare(rock);
    const name = rock.split('&')[0].replace('=', '-');
    save(`${name}-three`, textured.three);
    save(`${name}-preview`, textured.preview);
    save(`${name}-three-untextured`, flat.three);
    const line = `${rock}: silhouettes overlap ${(100 * textured.iou).toFixed(1)} %, mean |ΔY| inside ` +
                 `${textured.difference.toFixed(1)} levels (mean Y three ${textured.threeLuma.toFixed(1)}, preview ` +
                 `${textured.previewLuma.toFixed(1)}); untextured GLB ${flat.difference.toFixed(1)} levels`;
    lines.push(line);
    console.log(line);
    if (textured.iou < 0.95) fail(`${rock}: the silhouettes overlap only ${(100 * textured.iou).toFixed(1)} %`);
    if (textured.difference >= 12) fail(`${rock}: mean luminance difference ${textured.difference.toFixed(1)} ≥ 12`);
  }
  // Quantized UVs and tangents (KHR_mesh_quantization, and EXT_meshopt_compression over it) look the same.
  for (const compress of ['quantize', 'meshopt']) {
    const rock = 'seed=5&iterations=5&normals=mix&mix=1&textures=1024&compress=' + compress;
    const r = await compare(rock);
    console.log(`${rock}: silhouettes overlap ${(100 * r.iou).toFixed(1)} %, mean |ΔY| inside ${r.difference.toFixed(1)} levels`);
    if (r.iou < 0.95 || r.difference >= 12) fail(`${rock} does not look like its preview`);
  }
  // A coarser level served alone carries maps baked from the finer rock (rock/normal_transfer.hpp):
  // 5,120 triangles that look like the 327,680 of iterations 7.
  {
    const rock = 'seed=5&iterations=5&lod=2&textures=1024';
    const r = await compare(rock);
    const flat = await compare('seed=5&iterations=5&lod=2');
    save('lod2-three', r.three);
    save('lod2-preview', r.preview);
    console.log(`${rock} (${r.triangles} triangles) beside the preview of ${r.reference}: silhouettes overlap ` +
                `${(100 * r.iou).toFixed(1)} %, mean |ΔY| inside ${r.difference.toFixed(1)} levels; untextured ` +
                `${flat.difference.toFixed(1)} levels`);
    if (!r.reference.includes('iterations=7')) fail(`${rock}: its maps are not baked from iterations 7 (${r.reference})`);
    if (r.iou < 0.95 || r.difference >= 12) fail(`${rock} does not look like the finer rock's preview`);
  }
  // Levels of detail of a textured rock share its maps: a coarser level drawn with them still
  // looks like the full rock's preview.
  for (const level of [2, 4]) {
    const rock = 'seed=5&iterations=5&textures=1024&lods=true';
    const r = await compare(rock, level);
    if (level === 4) save('lod4-three', r.three);
    console.log(`${rock}, LOD${level} alone (${r.triangles} triangles): silhouettes overlap ${(100 * r.iou).toFixed(1)} %, ` +
                `mean |ΔY| inside ${r.difference.toFixed(1)} levels`);
    if (Math.abs(r.triangles - (20480 >> level)) > 0.1 * (20480 >> level))
      fail(`LOD${level} drew ${r.triangles} triangles, not ${20480 >> level} ± 10 %`);
    if (r.iou < 0.95 || r.difference >= 12) fail(`LOD${level} of ${rock} does not look like the rock's preview`);
  }
  if (errors.length) fail('console errors: ' + errors.join(' | '));
} finally {
  await browser.close();
}
