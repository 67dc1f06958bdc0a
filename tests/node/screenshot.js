'use strict';
// The screenshot of docs/watch.png: `lancer watch` on a copy of Annex A, after a typo was
// saved into it (the last good image dimmed, the diagnostic beside it).
//   node tests/node/screenshot.js LANCER OUTPUT.png
const fs = require('fs');
const os = require('os');
const path = require('path');
const { startWatch, stopWatch, launchBrowser } = require('./watch_helpers');

async function main() {
  const [lancer, output] = process.argv.slice(2);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'lancer-shot-'));
  const scene = path.join(dir, 'annex-a.scn');
  const text = fs.readFileSync(path.join(__dirname, '../../examples/annex-a.scn'), 'utf8');
  fs.writeFileSync(scene, text);
  const watch = await startWatch(path.resolve(lancer), ['--width', '480', '--height', '360', 'annex-a.scn'], dir);
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1100, height: 470 });
    await page.goto(watch.url);
    await page.waitForFunction(() => document.getElementById('image').dataset.preview === 'false',
                               { timeout: 60000 });
    fs.writeFileSync(scene, text.replace('radius 100.0', 'radius 100.0\n  colr 1, 2, 3'));
    await page.waitForFunction(() => document.querySelector('.diagnostic'), { timeout: 60000 });
    await new Promise((resolve) => setTimeout(resolve, 400));  // the dimming transition
    await page.screenshot({ path: output });
  } finally {
    await browser.close();
    await stopWatch(watch.process);
    fs.rmSync(dir, { recursive: true, force: true });
  }
}

main().catch((error) => { console.error(error); process.exit(1); });
