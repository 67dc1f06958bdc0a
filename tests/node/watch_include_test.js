'use strict';
// `lancer watch` follows the files a scene includes: saving the included file re-checks and
// re-renders; saving another file of the folder does not. usage: watch_include_test.js LANCER
const assert = require('assert');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { startWatch, stopWatch, followEvents, waitFor } = require('./watch_helpers');

async function main() {
  const lancer = process.argv[2];
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'lancer-include-'));
  fs.mkdirSync(path.join(dir, 'parts'));
  const part = path.join(dir, 'parts', 'light.scn');
  fs.writeFileSync(part, 'put light rotation 0, 0, 0 intensity 1 end\n');
  const scene = path.join(dir, 'scene.scn');
  fs.writeFileSync(scene, 'include "parts/light.scn"\nput sphere center 0, 0, 10 radius 3 end\n');
  const watch = await startWatch(lancer, ['--width', '80', '--height', '60', scene]);
  const { states, request } = followEvents(watch.url);
  try {
    const first = await waitFor(states, (s) => s.phase === 'done', 60000, 'the first image');
    // Another file in the folders: no new check.
    const seen = states.all.length;
    fs.writeFileSync(path.join(dir, 'parts', 'other.scn'), '# not included\n');
    fs.writeFileSync(path.join(dir, 'notes.txt'), 'not a dependency\n');
    await new Promise((resolve) => setTimeout(resolve, 1000));
    assert.deepStrictEqual(states.all.slice(seen), [], 'an unrelated file started a check');
    // The included file: a new check and a new image.
    fs.writeFileSync(part, 'put light rotation 0.5, 0, 0 intensity 1 end\n');
    const next = await waitFor(states, (s) => s.image && s.image.version > first.image.version &&
                                              s.phase === 'done', 60000, 'a new image');
    assert.strictEqual(next.errors, 0);
    assert.strictEqual(fs.readFileSync(scene, 'utf8'),
                       'include "parts/light.scn"\nput sphere center 0, 0, 10 radius 3 end\n');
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
