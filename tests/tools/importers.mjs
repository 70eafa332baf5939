// What real importers make of glTF files: Babylon.js and three.js in Chromium, glTF-Transform in
// Node, assimp from Debian. One JSON line per file and client on stdout:
//   {"file", "client", "loaded", "error", "drawn": [{name, triangles}], "materials", "images",
//    "lod_levels", "collider": "hidden" | "drawn" | "absent", "body": true | false}
// "drawn" are the meshes the client would render (enabled, visible, in the scene); "body" says
// whether the root node with the rigid body's extras survived loading.
//   node tests/tools/importers.mjs [--clients babylon,three,gltf-transform,assimp] a.glb ...
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { launchChromium } from '../browser/chromium.mjs';
import { importTool } from './tool_import.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const modules = path.join(here, '../../tools/node_modules');

let args = process.argv.slice(2);
let clients = ['babylon', 'three', 'gltf-transform', 'assimp'];
if (args[0] === '--clients') {
  clients = args[1].split(',');
  args = args.slice(2);
}
const files = args;
const emit = (row) => console.log(JSON.stringify(row));
const isCollider = (name) => /-convcolonly$/.test(name || '');

// glTF-Transform: a document model, so "drawn" is every node with a mesh reachable from the scene.
async function gltfTransform(file) {
  const { NodeIO } = await importTool('@gltf-transform/core');
  const { ALL_EXTENSIONS } = await importTool('@gltf-transform/extensions');
  const { MeshoptDecoder } = await importTool('meshoptimizer');
  await MeshoptDecoder.ready;
  const io = new NodeIO().registerExtensions(ALL_EXTENSIONS).registerDependencies({ 'meshopt.decoder': MeshoptDecoder });
  const doc = await io.read(file);
  const root = doc.getRoot();
  const drawn = [];
  let collider = 'absent', body = false;
  const visit = (node) => {
    if (node.getExtras()?.rockd?.physics) body = true;
    const mesh = node.getMesh();
    if (isCollider(node.getName())) collider = mesh ? 'drawn' : 'hidden';
    if (mesh) {
      let triangles = 0;
      for (const p of mesh.listPrimitives()) triangles += (p.getIndices()?.getCount() ?? 0) / 3;
      drawn.push({ name: node.getName(), triangles });
    }
    node.listChildren().forEach(visit);
  };
  for (const scene of root.listScenes()) scene.listChildren().forEach(visit);
  // MSFT_lod is not one of glTF-Transform's extensions: its levels are the nodes outside the scene.
  const inScene = new Set();
  const mark = (n) => { inScene.add(n); n.listChildren().forEach(mark); };
  root.listScenes().forEach((s) => s.listChildren().forEach(mark));
  const outside = root.listNodes().filter((n) => !inScene.has(n) && n.getMesh()).length;
  return { drawn, materials: root.listMaterials().length, images: root.listTextures().length,
           lod_levels: outside ? outside + 1 : 1, collider, body };
}

// assimp: `assimp info`, which counts what it imported (its scene graph drops nodes outside glTF's
// scene, so every mesh it lists is drawn).
function assimp(file) {
  const out = execFileSync('assimp', ['info', file], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
  const count = (label) => Number((out.match(new RegExp(label + ':\\s+(\\d+)')) || [0, 0])[1]);
  const meshSection = out.slice(out.indexOf('Meshes:  (name)'), out.indexOf('Named Materials'));
  const meshLines = meshSection.split('\n').filter((l) => /^\s+\d+ \(/.test(l));
  const drawn = meshLines.map((l) => {
    const m = l.match(/\((.*?)\):?\s*\[(\d+) \/ \d+ \/ (\d+)/);
    return { name: m ? m[1] : l.trim(), triangles: m ? Number(m[3]) : 0 };
  });
  const nodeTree = out.slice(out.indexOf('Node hierarchy'));
  return { drawn, materials: count('Materials'), images: count('Textures \\(embed\\.\\)'), lod_levels: 1,
           collider: /convcolonly/.test(nodeTree) ? (drawn.some((d) => /collider/.test(d.name)) ? 'drawn' : 'hidden') : 'absent',
           body: /rock-[0-9a-f]{16}\b/.test(nodeTree) };
}

// Babylon.js and three.js in one page; the GLB bytes and the libraries are served from disk.
async function browserClients(wanted) {
  const browser = await launchChromium();
  const origin = 'http://importers.test';
  const page = await browser.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.route(origin + '/**', (route) => {
    const url = new URL(route.request().url());
    if (url.pathname === '/') {
      return route.fulfill({ contentType: 'text/html', body:
        '<!doctype html><html><head><script type="importmap">{"imports":{"three":"/node_modules/three/build/three.module.js",' +
        '"three/addons/":"/node_modules/three/examples/jsm/"}}</script>' +
        '<script src="/node_modules/babylonjs/babylon.js"></script>' +
        '<script src="/node_modules/babylonjs-loaders/babylonjs.loaders.min.js"></script>' +
        '</head><body><canvas id="c" width="64" height="64"></canvas></body></html>' });
    }
    if (url.pathname === '/empty.js') return route.fulfill({ contentType: 'text/javascript', body: '' });
    const file = url.pathname.startsWith('/node_modules/')
      ? path.join(modules, url.pathname.slice('/node_modules/'.length))
      : files[Number(url.pathname.slice(1).replace(/\.glb$/, ''))];
    if (!file || !fs.existsSync(file)) return route.fulfill({ status: 404, body: '' });
    const type = file.endsWith('.js') || file.endsWith('.mjs') ? 'text/javascript' : 'application/octet-stream';
    return route.fulfill({ contentType: type, body: fs.readFileSync(file) });
  });
  await page.goto(origin + '/', { waitUntil: 'load' });
  for (let i = 0; i < files.length; ++i) {
    for (const client of wanted) {
      const result = await page.evaluate(async ({ i, client }) => {
        const isCollider = (name) => /-convcolonly$/.test(name || '');
        const url = '/' + i + '.glb';
        try {
          if (client === 'babylon') {
            const { MeshoptDecoder } = await import('/node_modules/meshoptimizer/meshopt_decoder.mjs');
            window.MeshoptDecoder = MeshoptDecoder;
            BABYLON.MeshoptCompression.Configuration = { decoder: { url: '/empty.js' } };
            const engine = window.engine || (window.engine = new BABYLON.NullEngine());
            const scene = new BABYLON.Scene(engine);
            // Wait for every level MSFT_lod loads progressively, not just the first.
            const complete = new Promise((resolve) => {
              const observer = BABYLON.SceneLoader.OnPluginActivatedObservable.add((loader) => {
                BABYLON.SceneLoader.OnPluginActivatedObservable.remove(observer);
                loader.onCompleteObservable.addOnce(resolve);
              });
            });
            await BABYLON.SceneLoader.AppendAsync(url, undefined, scene, undefined, '.glb');
            await complete;
            const drawn = scene.meshes
              .filter((m) => m.isEnabled() && m.isVisible && m.getTotalVertices() > 0 && !m.isDisposed())
              .map((m) => ({ name: m.name, triangles: m.getTotalIndices() / 3 }));
            const colliderNode = scene.transformNodes.concat(scene.meshes).find((n) => isCollider(n.name));
            const drawnCollider = drawn.some((d) => /collider|convcolonly/.test(d.name));
            const body = scene.transformNodes.concat(scene.meshes)
              .some((n) => n.metadata?.gltf?.extras?.rockd?.physics && !n.isDisposed());
            const lodNames = new Set(drawn.map((d) => (d.name.match(/_LOD\d/) || [''])[0]).filter(Boolean));
            const out = { drawn, materials: scene.materials.filter((m) => m.name !== 'default material').length,
                          images: new Set(scene.materials.flatMap((m) => [m.albedoTexture, m.bumpTexture, m.metallicTexture, m.ambientTexture]).filter(Boolean).map((t) => t.getInternalTexture()?.uniqueId ?? t.uniqueId)).size, lod_levels: lodNames.size || 1,
                          collider: drawnCollider ? 'drawn' : colliderNode ? 'hidden' : 'absent', body };
            scene.dispose();
            return out;
          }
          const THREE = await import('three');
          const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
          const { MeshoptDecoder } = await import('three/addons/libs/meshopt_decoder.module.js');
          const gltf = await new GLTFLoader().setMeshoptDecoder(MeshoptDecoder).loadAsync(url);
          const drawn = [];
          const materials = new Set(), images = new Set();
          let collider = 'absent', body = false;
          gltf.scene.traverse((o) => {
            // The collider node, or (a mesh of several primitives) a mesh beneath it.
            if (isCollider(o.name) && collider === 'absent') collider = 'hidden';
            if (o.isMesh && (isCollider(o.name) || isCollider(o.parent?.name))) collider = 'drawn';
            if (o.userData?.rockd?.physics) body = true;
            if (o.isMesh && o.visible) {
              drawn.push({ name: o.name, triangles: (o.geometry.index ? o.geometry.index.count : o.geometry.attributes.position.count) / 3 });
              materials.add(o.material.uuid);
              for (const k of ['map', 'normalMap', 'roughnessMap', 'aoMap']) if (o.material[k]) images.add(o.material[k].source.uuid);
            }
          });
          return { drawn, materials: materials.size, images: images.size, lod_levels: 1, collider, body };
        } catch (e) {
          return { error: String(e && e.message || e) };
        }
      }, { i, client });
      emit({ file: files[i], client, loaded: !result.error, ...result });
    }
  }
  await browser.close();
  if (errors.length) console.error(errors.join('\n'));
}

const browserWanted = clients.filter((c) => c === 'babylon' || c === 'three');
if (browserWanted.length) await browserClients(browserWanted);
for (const file of files) {
  for (const client of clients.filter((c) => c === 'gltf-transform' || c === 'assimp')) {
    try {
      emit({ file, client, loaded: true, ...(client === 'assimp' ? assimp(file) : await gltfTransform(file)) });
    } catch (e) {
      const message = (String(e.stdout || '') + String(e.stderr || '') + String(e.message || e)).split('\n').find((l) => /error/i.test(l)) || String(e.message || e);
      emit({ file, client, loaded: false, error: message.trim().slice(0, 200) });
    }
  }
}
