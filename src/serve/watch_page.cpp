#include "serve/watch_page.h"

namespace lancer::serve {

const char* const kWatchPage = R"html(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>lancer watch</title>
<style>
  body { margin: 0; font: 14px/1.4 system-ui, sans-serif; background: #1e1f22; color: #ddd; }
  header { display: flex; gap: 1em; align-items: baseline; padding: .6em 1em; background: #2b2d31; }
  header h1 { font-size: 1em; margin: 0; font-weight: 600; }
  #status { color: #aaa; }
  #status.errors { color: #ff7b72; }
  progress { width: 12em; height: .7em; }
  main { display: flex; flex-wrap: wrap; gap: 1em; padding: 1em; align-items: flex-start; }
  #frame { position: relative; background: #000; line-height: 0; }
  #image { display: block; max-width: calc(100vw - 2em); height: auto; transition: opacity .2s; }
  #image.dimmed { opacity: .3; filter: grayscale(1); }
  #placeholder { color: #888; padding: 2em; line-height: 1.4; }
  #stats { color: #aaa; font-size: 12px; margin-top: .4em; }
  #diagnostics { flex: 1 1 30em; min-width: 20em; }
  .diagnostic { background: #2b2d31; border-left: 3px solid #ff7b72; margin-bottom: .6em;
                padding: .4em .8em; }
  .diagnostic.warning { border-left-color: #e3b341; }
  .diagnostic .where { color: #79c0ff; font-family: ui-monospace, monospace; }
  .diagnostic pre { margin: .3em 0 0; white-space: pre; overflow-x: auto;
                    font: 13px/1.35 ui-monospace, monospace; color: #ddd; }
</style>
</head>
<body>
<header>
  <h1 id="scene">lancer watch</h1>
  <span id="status">connecting…</span>
  <progress id="progress" max="1" value="0"></progress>
</header>
<main>
  <div>
    <div id="frame"><div id="placeholder">waiting for the first image…</div>
      <img id="image" alt="the rendered scene" hidden></div>
    <div id="stats"></div>
  </div>
  <div id="diagnostics"></div>
</main>
<script src="/app.js"></script>
</body>
</html>
)html";

const char* const kWatchScript = R"js('use strict';
// Follows the server's state through Server-Sent Events: no polling.
const $ = (id) => document.getElementById(id);
let shownVersion = 0;

function describe(state) {
  if (state.phase === 'unreadable') return 'cannot read the scene';
  if (state.errors > 0) return state.errors + (state.errors === 1 ? ' error' : ' errors');
  return { checking: 'checking…', preview: 'rendering the preview…',
           rendering: 'rendering…', done: 'done' }[state.phase] || state.phase;
}

function showDiagnostics(list) {
  const box = $('diagnostics');
  box.replaceChildren();
  for (const d of list) {
    const item = document.createElement('div');
    item.className = 'diagnostic ' + d.severity;
    item.dataset.line = d.line;
    item.dataset.column = d.column;
    const where = document.createElement('div');
    where.className = 'where';
    where.textContent = d.file + ':' + d.line + ':' + d.column + ': ' + d.severity + ': ' +
                        d.message;
    const text = document.createElement('pre');
    // The excerpt with its caret and the notes, as `lancer check` prints them.
    text.textContent = d.text.split('\n').slice(1).join('\n');
    item.append(where, text);
    box.append(item);
  }
}

function showImage(state) {
  const image = $('image');
  image.classList.toggle('dimmed', state.errors > 0);
  if (!state.image || state.image.version === shownVersion) return;
  const version = state.image.version;
  const next = new Image();
  next.onload = () => {
    if (version < shownVersion) return;
    shownVersion = version;
    image.src = next.src;
    image.width = state.target.width;  // the preview is shown at the final size
    image.dataset.version = version;
    image.dataset.preview = state.image.preview;
    image.hidden = false;
    $('placeholder').hidden = true;
  };
  next.src = '/image.png?v=' + version;
}

function count(n, what) { return n + ' ' + what + (n === 1 ? '' : 's'); }

function showStats(s) {
  if (!s) return;
  const seconds = s.build_seconds + s.render_seconds;
  $('stats').textContent = s.width + ' × ' + s.height + ', ' + s.samples_per_pixel + ' spp, ' +
      count(s.objects, 'object') + ', ' + count(s.lights, 'light') + ' — ' + seconds.toFixed(2) + ' s, ' +
      (s.rays / Math.max(seconds, 1e-6) / 1e6).toFixed(1) + ' Mrays/s';
}

function update(state) {
  $('scene').textContent = state.scene;
  document.title = state.scene + ' — lancer watch';
  const status = $('status');
  status.textContent = describe(state);
  status.classList.toggle('errors', state.errors > 0);
  $('progress').value = state.phase === 'done' ? 1 : state.progress;
  showDiagnostics(state.diagnostics);
  showImage(state);
  showStats(state.stats);
}

const events = new EventSource('/events');
events.onmessage = (event) => update(JSON.parse(event.data));
events.onerror = () => { $('status').textContent = 'disconnected, retrying…'; };
)js";

}  // namespace lancer::serve
