'use strict';
// Starting `lancer watch` and the Debian Chromium (headless, through the DevTools protocol).
const { spawn } = require('child_process');
const puppeteer = require('puppeteer-core');

const CHROMIUM = process.env.LANCER_CHROMIUM || '/usr/bin/chromium';

// Starts `lancer watch ARGS...` (in the folder cwd, when given); resolves with { process, url } once it prints its address.
function startWatch(lancer, args, cwd) {
  return new Promise((resolve, reject) => {
    const child = spawn(lancer, ['watch', '--port', '0', ...args], { stdio: ['ignore', 'pipe', 'pipe'], cwd });
    let out = '';
    const timer = setTimeout(() => reject(new Error('lancer watch printed no address: ' + out)), 60000);
    child.stderr.on('data', (data) => process.stderr.write('[watch] ' + data));
    child.stdout.on('data', (data) => {
      out += data;
      const match = out.match(/on (http:\/\/\S+)/);
      if (match) {
        clearTimeout(timer);
        resolve({ process: child, url: match[1] });
      }
    });
    child.on('exit', (code) => reject(new Error('lancer watch exited early with ' + code + ': ' + out)));
  });
}

// Stops it with SIGTERM; resolves with its exit code.
function stopWatch(child) {
  return new Promise((resolve) => {
    if (child.exitCode !== null) return resolve(child.exitCode);
    child.removeAllListeners('exit');
    child.on('exit', (code, signal) => resolve(code === null ? signal : code));
    child.kill('SIGTERM');
  });
}

function launchBrowser() {
  return puppeteer.launch({
    executablePath: CHROMIUM,
    headless: true,
    // As root Chromium refuses to start without --no-sandbox.
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run'],
    protocolTimeout: 120000,
  });
}

// Follows the server's event stream; returns { states, request } where waitFor(states, ...)
// resolves with the first state after now that satisfies a predicate.
function followEvents(url) {
  const http = require('http');
  const states = { listeners: [], all: [] };
  const request = http.get(url + 'events', (response) => {
    let buffer = '';
    response.setEncoding('utf8');
    response.on('data', (chunk) => {
      buffer += chunk;
      let end;
      while ((end = buffer.indexOf('\n\n')) >= 0) {
        const event = buffer.slice(0, end);
        buffer = buffer.slice(end + 2);
        if (!event.startsWith('data: ')) continue;
        const state = JSON.parse(event.slice(6));
        states.all.push(state);
        states.listeners = states.listeners.filter((listener) => !listener(state));
      }
    });
  });
  request.on('error', () => {});
  return { states, request };
}

function waitFor(states, predicate, ms, what) {
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('timed out waiting for ' + what)), ms);
    states.listeners.push((state) => {
      if (!predicate(state)) return false;
      clearTimeout(timer);
      resolve(state);
      return true;
    });
  });
}

module.exports = { startWatch, stopWatch, launchBrowser, followEvents, waitFor };
