'use strict';
// `lancer watch` in a real browser: headless Chromium opens the page; the image appears with
// the right size and colours; a mistake written into the scene shows its message and line
// within 2 s, the last image dimmed; fixing it brings a new image. usage: browser_test.js LANCER
const assert = require('assert');
const { spawnSync } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { startWatch, stopWatch, launchBrowser } = require('./watch_helpers');

const WIDTH = 160, HEIGHT = 120;
// A red sphere in the middle of the view, on a black background.
const GOOD = `ambient 0.6
camera distance 2 angle 0.8 end
put light rotation 0, 0, 0 intensity 1 end
put sphere center 0, 0, 10 radius 3
  color 255, 0, 0
end
`;
const BAD = GOOD.replace('color 255, 0, 0', 'colr 255, 0, 0');  // line 5, column 3

// Fraction of pixels that are not black, and the colour of the centre pixel.
function readPixels() {
  const image = document.getElementById('image');
  const canvas = document.createElement('canvas');
  canvas.width = image.naturalWidth;
  canvas.height = image.naturalHeight;
  const context = canvas.getContext('2d');
  context.drawImage(image, 0, 0);
  const data = context.getImageData(0, 0, canvas.width, canvas.height).data;
  let lit = 0;
  for (let i = 0; i < data.length; i += 4) lit += data[i] + data[i + 1] + data[i + 2] > 30;
  const centre = ((canvas.height >> 1) * canvas.width + (canvas.width >> 1)) * 4;
  return { lit: lit / (data.length / 4), centre: [data[centre], data[centre + 1], data[centre + 2]] };
}

async function waitForFinalImage(page, after) {
  await page.waitForFunction((after) => {
    const image = document.getElementById('image');
    return !image.hidden && image.dataset.preview === 'false' && Number(image.dataset.version) > after &&
           image.complete && image.naturalWidth > 0;
  }, { timeout: 60000, polling: 50 }, after);
  return page.evaluate(() => {
    const image = document.getElementById('image');
    return { version: Number(image.dataset.version), width: image.naturalWidth, height: image.naturalHeight };
  });
}

async function checkOnlyItsOwnFiles(page) {
  const statuses = await page.evaluate(async () => {
    const result = {};
    for (const url of ['/scene.scn', '/etc/passwd', '/%2e%2e/scene.scn', '/index.html', '/app.js', '/image.png'])
      result[url] = (await fetch(url)).status;
    return result;
  });
  assert.deepStrictEqual(statuses, { '/scene.scn': 404, '/etc/passwd': 404, '/%2e%2e/scene.scn': 404,
                                     '/index.html': 404, '/app.js': 200, '/image.png': 200 });
}

// Bad usage is refused with exit status 2 and a message, before anything is served.
function checkUsageErrors(lancer, scene, url) {
  const run = (args) => spawnSync(lancer, ['watch', ...args], { encoding: 'utf8', timeout: 30000 });
  const missing = run(['--port', '0', scene + '.missing']);
  assert.strictEqual(missing.status, 2);
  assert.match(missing.stderr, /lancer watch: cannot read '.*\.missing': not a file/);
  const taken = run(['--port', new URL(url).port, scene]);  // the port of the running server
  assert.strictEqual(taken.status, 2);
  assert.match(taken.stderr, /cannot listen on 127\.0\.0\.1:\d+/);
  const port = run(['--port', '70000', scene]);
  assert.strictEqual(port.status, 2);
}

async function main() {
  const lancer = process.argv[2];
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'lancer-watch-'));
  const scene = path.join(dir, 'scene.scn');
  fs.writeFileSync(scene, GOOD);
  const watch = await startWatch(lancer, ['--width', String(WIDTH), '--height', String(HEIGHT), scene]);
  assert.match(watch.url, /^http:\/\/127\.0\.0\.1:\d+\/$/);  // loopback by default
  checkUsageErrors(lancer, scene, watch.url);
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    const requested = [];
    page.on('request', (request) => requested.push(request.url()));
    await page.goto(watch.url);

    const first = await waitForFinalImage(page, 0);
    assert.deepStrictEqual([first.width, first.height], [WIDTH, HEIGHT]);
    const pixels = await page.evaluate(readPixels);
    assert.ok(pixels.lit > 0.1 && pixels.lit < 0.9, 'lit fraction ' + pixels.lit);
    const [r, g, b] = pixels.centre;
    assert.ok(r > 100 && g < 40 && b < 40, 'the centre is the red sphere: ' + pixels.centre);
    // The scene has one sphere and one light: the counts, in the singular.
    assert.match(await page.$eval('#stats', (e) => e.textContent),
                 /^160 × 120, \d+ spp, 1 object, 1 light — \d+\.\d\d s, /);

    // A mistake: its message and line on the page within 2 s, the last image kept, dimmed.
    const saved = Date.now();
    fs.writeFileSync(scene, BAD);
    await page.waitForFunction(() => {
      const text = document.getElementById('diagnostics').textContent;
      return text.includes("unknown property 'colr'") && text.includes('scene.scn:5:3');
    }, { timeout: 30000, polling: 'mutation' });
    const shownAfter = Date.now() - saved;
    console.log('error shown ' + shownAfter + ' ms after the save');
    assert.ok(shownAfter < 2000, 'the error took ' + shownAfter + ' ms to appear');
    assert.ok(await page.evaluate(() => {
      const image = document.getElementById('image');
      return image.classList.contains('dimmed') && !image.hidden;
    }), 'the last good image stays, dimmed');
    assert.ok((await page.$eval('#diagnostics pre', (e) => e.textContent)).includes('^~~~'), 'a caret');

    // The fix: a new image, no diagnostics, not dimmed.
    fs.writeFileSync(scene, GOOD.replace('255, 0, 0', '0, 0, 255'));
    const second = await waitForFinalImage(page, first.version);
    assert.deepStrictEqual([second.width, second.height], [WIDTH, HEIGHT]);
    const fixed = await page.evaluate(readPixels);
    assert.ok(fixed.centre[2] > 100 && fixed.centre[0] < 40, 'now blue: ' + fixed.centre);
    assert.strictEqual(await page.$eval('#diagnostics', (e) => e.children.length), 0);
    assert.ok(!(await page.$eval('#image', (e) => e.classList.contains('dimmed'))));

    await checkOnlyItsOwnFiles(page);
    for (const url of requested) assert.ok(url.startsWith(watch.url), 'an external request: ' + url);
    assert.strictEqual(fs.readFileSync(scene, 'utf8'), GOOD.replace('255, 0, 0', '0, 0, 255'));
  } finally {
    await browser.close();
    const status = await stopWatch(watch.process);
    assert.strictEqual(status, 0, 'lancer watch exit status');
    fs.rmSync(dir, { recursive: true, force: true });
  }
  console.log('ok');
}

main().catch((error) => {
  console.error(error);
  process.exit(1);
});
