// The gallery in a real browser: Debian's chromium driven by playwright-core.
//   node tests/browser/gallery_test.mjs http://127.0.0.1:PORT SCREENSHOT.png
// Checks: no console errors; every preview image decodes; changing a control changes the
// images (and the URL); a tile opens the three.js view, which loads the GLB through GLTFLoader.
import { launchChromium } from './chromium.mjs';

const [base, screenshot] = process.argv.slice(2);
const fail = (message) => { console.error('FAIL: ' + message); process.exit(1); };

const browser = await launchChromium();
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 4000 } });  // tall: every lazy tile loads
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));

  const decodedImages = () => page.$$eval('main img', (imgs) => imgs.map((i) => [i.complete && i.naturalWidth > 0, i.src]));
  const waitForImages = async (count = 24) => {
    await page.waitForFunction((n) => {
      const imgs = [...document.querySelectorAll('main img')];
      return imgs.length === n && imgs.every((i) => i.complete);
    }, count, { timeout: 90000 });
    const images = await decodedImages();
    if (images.length !== count) fail(`expected ${count} tiles, got ${images.length}`);
    const broken = images.filter(([ok]) => !ok);
    if (broken.length) fail(`${broken.length} previews did not decode, e.g. ${broken[0][1]}`);
    return images.map(([, src]) => src);
  };

  await page.goto(base + '/', { waitUntil: 'load' });
  const before = await waitForImages();
  // The controls come from /params.json: every value of the schema's base row is offered.
  const schema = await (await page.request.get(base + '/params.json')).json();
  const offered = await page.$$eval('select[name=base] option', (os) => os.map((o) => o.value));
  const bases = schema.mesh.find((r) => r.name === 'base').values;
  if (offered.join() !== bases.join()) fail(`base offers ${offered} but the schema has ${bases}`);

  await page.selectOption('select[name=base]', 'cube');
  const after = await waitForImages();
  if (after.every((src, i) => src === before[i])) fail('changing base did not change the previews');
  if (!after[0].includes('base=cube')) fail('previews do not follow the base control: ' + after[0]);
  if (!page.url().includes('base=cube')) fail('the URL does not follow the controls: ' + page.url());

  // The presets view: a heading and a row of previews per preset of the schema, each tile that preset.
  await page.setViewportSize({ width: 1600, height: 9000 });  // every lazy tile of every row loads
  await page.selectOption('select[name=view]', 'presets');
  const rows = await waitForImages(schema.presets.length * 6);
  const headings = await page.$$eval('main h2', (hs) => hs.map((h) => h.firstChild.textContent));
  if (headings.join() !== schema.presets.map((p) => p.name).join()) fail(`presets view shows ${headings}`);
  for (const [i, p] of schema.presets.entries())
    if (!rows[i * 6].includes('preset=' + p.name)) fail(`row ${p.name} shows ${rows[i * 6]}`);
  await page.screenshot({ path: screenshot.replace(/\.png$/, '') + '-presets.png', fullPage: false });
  await page.setViewportSize({ width: 1280, height: 4000 });
  await page.selectOption('select[name=view]', 'seeds');
  await waitForImages();

  // Links of a tile lead to the rock in each format.
  const links = await page.$$eval('main .tile:first-child a', (as) => as.map((a) => a.href));
  for (const link of links) {
    const r = await page.request.get(link);
    if (r.status() !== 200) fail(`${link} answered ${r.status()}`);
  }

  // At phone width the grid reflows: nothing wider than the screen.
  const phone = await browser.newPage({ viewport: { width: 390, height: 844 } });
  phone.on('pageerror', (e) => errors.push(String(e)));
  await phone.goto(base + '/', { waitUntil: 'load' });
  const overflow = await phone.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
  if (overflow > 0) fail(`the gallery is ${overflow}px wider than a phone screen`);
  const columns = await phone.evaluate(() => getComputedStyle(document.querySelector('main')).gridTemplateColumns.split(' ').length);
  if (columns !== 2) fail(`expected 2 columns at phone width, got ${columns}`);
  await phone.close();

  // three.js loads every compression of the same rock with the same vertex count: quantized
  // (KHR_mesh_quantization) and meshopt-compressed (EXT_meshopt_compression, MeshoptDecoder).
  const counts = await page.evaluate(async () => {
    const { GLTFLoader } = await import('three/addons/loaders/GLTFLoader.js');
    const { MeshoptDecoder } = await import('three/addons/libs/meshopt_decoder.module.js');
    const loader = new GLTFLoader().setMeshoptDecoder(MeshoptDecoder);
    const out = {};
    for (const compress of ['none', 'quantize', 'meshopt']) {
      const gltf = await loader.loadAsync(`/rock?seed=11&lods=true&compress=${compress}`);
      let vertices = 0, meshes = 0;
      gltf.scene.traverse((o) => { if (o.isMesh) { meshes++; vertices += o.geometry.attributes.position.count; } });
      const box = new (await import('three')).Box3().setFromObject(gltf.scene);
      out[compress] = { vertices, meshes, size: box.max.x - box.min.x };
    }
    return out;
  });
  for (const c of ['quantize', 'meshopt']) {
    if (counts[c].vertices !== counts.none.vertices || counts[c].meshes !== counts.none.meshes)
      fail(`compress=${c} loads ${JSON.stringify(counts[c])} in three.js, compress=none ${JSON.stringify(counts.none)}`);
    if (Math.abs(counts[c].size - counts.none.size) > 1e-3 * counts.none.size)
      fail(`compress=${c} is ${counts[c].size} wide in three.js, compress=none ${counts.none.size}`);
  }

  await page.click('main .tile:first-child button');
  await page.waitForFunction(() => window.rockdViewerLoaded, null, { timeout: 60000 });
  // The 3D view shows the rock with its baked maps (textures issue).
  const viewed = await page.evaluate(() => [window.rockdViewerLoaded, window.rockdViewerTextured]);
  if (!viewed[0].includes('textures=') || !viewed[1]) fail(`the 3D view shows no baked maps: ${viewed}`);
  await page.waitForTimeout(500);
  await page.screenshot({ path: screenshot });
  if (errors.length) fail('console errors: ' + errors.join(' | '));
  console.log(`gallery: 24 previews decoded twice, controls update images and URL, 3D view loaded ${viewed[0]} with its maps; ` +
              `three.js vertices none/quantize/meshopt ${counts.none.vertices}/${counts.quantize.vertices}/${counts.meshopt.vertices}`);
} finally {
  await browser.close();
}
