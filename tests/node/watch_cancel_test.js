'use strict';
// A save during a long render cancels it: `lancer watch` starts a full render of the
// sphereflake that would take minutes (1600 x 1200, 64 samples per pixel); the scene is then
// replaced by a small one, whose preview must arrive long before the stale render could have
// ended. An event-stream client with Node's standard library, no browser.
// usage: watch_cancel_test.js LANCER SOURCE_DIR
const assert = require('assert');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { startWatch, stopWatch, followEvents, waitFor } = require('./watch_helpers');

async function main() {
  const [lancer, root] = process.argv.slice(2);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'lancer-cancel-'));
  const scene = path.join(dir, 'scene.scn');
  fs.copyFileSync(path.join(root, 'examples/sphereflake.scn'), scene);
  const watch = await startWatch(lancer, ['--width', '1600', '--height', '1200', '--spp', '64', scene]);
  const { states, request } = followEvents(watch.url);
  try {
    const first = await waitFor(states, (s) => s.image && s.image.preview && s.phase === 'rendering',
                                120000, 'the preview of the sphereflake');
    assert.ok(first.stats.objects > 7000);
    await new Promise((resolve) => setTimeout(resolve, 300));  // well into the full render
    const saved = Date.now();
    fs.writeFileSync(scene, 'put light rotation 0, 0, 0 intensity 1 end\n' +
                            'put sphere center 0, 0, 10 radius 3 end\n');
    const next = await waitFor(states, (s) => s.image && s.image.version > first.image.version,
                               60000, 'an image of the new scene');
    console.log('new preview ' + (Date.now() - saved) + ' ms after the save');
    assert.strictEqual(next.image.preview, true, 'the stale full image was not finished first');
    assert.strictEqual(next.stats.objects, 1, 'the image is of the new scene');
  } finally {
    request.destroy();
    assert.strictEqual(await stopWatch(watch.process), 0);
    fs.rmSync(dir, { recursive: true, force: true });
  }
  console.log('ok');
}

main().catch((error) => {
  console.error(error);
  process.exit(1);
});
