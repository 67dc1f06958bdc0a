'use strict';
// Save-to-preview latency of `lancer watch`: for each scene, RUNS saves of the file (its text
// with a changed comment), timing from the write to the diagnostics, to the preview image and
// to the full image reaching an event-stream client; and, as the baseline of the same run,
// a cold `lancer render` of the preview (a new process: read, check, render, write a PNG).
//   node bench/watch/latency.js LANCER [SCENE...]    (RUNS=5 WIDTH=800 HEIGHT=600 THREADS=2)
// Node's standard library only.
const { spawn, execFileSync } = require('child_process');
const fs = require('fs');
const http = require('http');
const os = require('os');
const path = require('path');

const RUNS = Number(process.env.RUNS || 5);
const WIDTH = Number(process.env.WIDTH || 800), HEIGHT = Number(process.env.HEIGHT || 600);
const THREADS = String(process.env.THREADS || 2);

function median(values) {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.floor(sorted.length / 2)];
}

function startWatch(lancer, scene) {
  const args = ['watch', '--port', '0', '--threads', THREADS, '--width', String(WIDTH),
                '--height', String(HEIGHT), scene];
  const child = spawn(lancer, args, { stdio: ['ignore', 'pipe', 'ignore'] });
  return new Promise((resolve, reject) => {
    let out = '';
    child.stdout.on('data', (data) => {
      out += data;
      const match = out.match(/on (http:\/\/\S+)/);
      if (match) resolve({ child, url: match[1] });
    });
    child.on('exit', (code) => reject(new Error('lancer watch exited with ' + code)));
  });
}

// Calls onState(state) for each event of the stream.
function follow(url, onState) {
  http.get(url + 'events', (response) => {
    let buffer = '';
    response.setEncoding('utf8');
    response.on('data', (chunk) => {
      buffer += chunk;
      let end;
      while ((end = buffer.indexOf('\n\n')) >= 0) {
        const event = buffer.slice(0, end);
        buffer = buffer.slice(end + 2);
        if (event.startsWith('data: ')) onState(JSON.parse(event.slice(6)));
      }
    });
  });
}

async function measure(lancer, example) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'lancer-latency-'));
  const scene = path.join(dir, path.basename(example));
  const text = fs.readFileSync(example, 'utf8');
  fs.writeFileSync(scene, text);
  const { child, url } = await startWatch(lancer, scene);
  let waiter = null;
  let lastImage = 0;
  follow(url, (state) => { if (waiter) waiter(state); });
  const next = (predicate) => new Promise((resolve) => {
    waiter = (state) => { if (predicate(state)) { waiter = null; resolve(state); } };
  });
  await next((s) => s.phase === 'done' && s.image && (lastImage = s.image.version));
  const times = { diagnostics: [], preview: [], full: [] };
  for (let run = 0; run < RUNS; ++run) {
    const saved = process.hrtime.bigint();
    const since = () => Number(process.hrtime.bigint() - saved) / 1e6;
    const checked = next((s) => s.phase !== 'checking' && s.check_seconds !== undefined &&
                                s.image && s.image.version === lastImage);
    fs.writeFileSync(scene, text + '\n# save ' + run + '\n');
    await checked;
    times.diagnostics.push(since());
    const preview = await next((s) => s.image && s.image.version > lastImage && s.image.preview);
    times.preview.push(since());
    const full = await next((s) => s.image && s.image.version > preview.image.version && !s.image.preview);
    times.full.push(since());
    lastImage = full.image.version;
  }
  child.kill('SIGTERM');
  // Baseline: a cold render of the preview, as a new process.
  const cold = [];
  const output = path.join(dir, 'preview.png');
  for (let run = 0; run < RUNS; ++run) {
    const start = process.hrtime.bigint();
    execFileSync(lancer, ['render', scene, '--quiet', '--threads', THREADS, '--spp', '1',
                          '--width', String(WIDTH >> 2), '--height', String(HEIGHT >> 2), '-o', output]);
    cold.push(Number(process.hrtime.bigint() - start) / 1e6);
  }
  fs.rmSync(dir, { recursive: true, force: true });
  return { diagnostics: median(times.diagnostics), preview: median(times.preview),
           full: median(times.full), cold: median(cold) };
}

async function main() {
  const [lancer, ...scenes] = process.argv.slice(2);
  const root = path.join(__dirname, '../..');
  const list = scenes.length ? scenes : ['examples/annex-a.scn', 'examples/sphereflake.scn'].map((s) => path.join(root, s));
  console.log(`save-to-preview latency, ${WIDTH}x${HEIGHT} (preview ${WIDTH >> 2}x${HEIGHT >> 2}, 1 spp; ` +
              `full 4 spp), ${THREADS} threads, median of ${RUNS} saves, ms`);
  console.log('| scene | diagnostics | preview | full image | cold `lancer render` of the preview | preview / cold |');
  console.log('|---|---|---|---|---|---|');
  for (const scene of list) {
    const r = await measure(lancer, scene);
    console.log(`| ${path.basename(scene)} | ${r.diagnostics.toFixed(0)} | ${r.preview.toFixed(0)} | ` +
                `${r.full.toFixed(0)} | ${r.cold.toFixed(0)} | ${(r.preview / r.cold).toFixed(2)} |`);
  }
  process.exit(0);
}

main().catch((error) => { console.error(error); process.exit(1); });
