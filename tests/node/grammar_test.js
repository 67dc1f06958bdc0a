'use strict';
// The VS Code grammar (editors/vscode) run by the real TextMate engine over every example
// and a few extra lines: each keyword, number, comment and string must get its scope. The
// expected classes come from a small tokenizer of this test, written from docs/language.md.
// usage: grammar_test.js SOURCE_DIR
const assert = require('assert');
const fs = require('fs');
const path = require('path');
const vsctm = require('vscode-textmate');
const oniguruma = require('vscode-oniguruma');

const CONTROL = ['if', 'then', 'else', 'end', 'proc', 'let', 'put', 'include', 'sphere', 'plane',
                 'box', 'light', 'camera', 'ambient', 'translate', 'rotate', 'scale', 'by', 'and',
                 'or', 'not', 'for', 'func', 'return', 'cylinder', 'cone', 'disc', 'torus',
                 'triangle', 'union', 'intersection', 'difference', 'mesh'];
const CONSTANTS = ['true', 'false', 'pi'];
const EXTRA = [
  'include "dir/a#b.scn" # a comment after a string',
  'let endpoint = 1e-3 + .5 + 12 * 2.5E+2 - 7.  # names that start like keywords',
  'let spherex = notice + piano + trueish',
  'proc décalé(flottant r) put sphere center 0, 0, 0 radius r end end',
  '  # an indented comment with "quotes" and 42',
  'func aire(flottant r) : flottant return pi * r * r end',
  'for i = 1 to 10 step 2 do let v = [i, 0.5, 1e2] put sphere center v.x, 0, 0 radius 1 end end',
  'let s = "a \\"quoted\\" name" let t = returned + format',
  'put difference cylinder base 0, 0, 0 apex 0, 1, 0 radius 1 end, torus major 1 minor 0.2 end end',
  'put union cone open end, disc hole 1 end, triangle a 0, 0, 0 end, intersection discs, cones end end',
  'put scale mesh file "models/vase.obj" smooth color 200, 80, 40 end by 2 end # meshes, meshy',
];

// What each piece of a line is, by this test's own reading of the language.
function classify(line) {
  const pieces = [];
  const pattern = /("(?:[^"\\]|\\.)*"?)|(#.*$)|((?:\d+\.\d*|\.\d+)(?:[eE][+-]?\d+)?|\d+[eE][+-]?\d+|\d+)|([\p{L}_][\p{L}\p{N}_]*)/gu;
  for (const match of line.matchAll(pattern)) {
    const [text, string, comment, number, word] = match;
    let kind = null;
    if (string) kind = 'string';
    else if (comment) kind = 'comment';
    else if (number) kind = 'number';
    else if (CONTROL.includes(word)) kind = 'keyword';
    else if (CONSTANTS.includes(word)) kind = 'constant';
    else kind = 'name';
    pieces.push({ kind, text, start: match.index, end: match.index + text.length });
  }
  return pieces;
}

const EXPECTED_SCOPE = {
  string: 'string.quoted.double.lancer',
  comment: 'comment.line.number-sign.lancer',
  number: 'constant.numeric.',
  keyword: 'keyword.',
  constant: 'constant.language.lancer',
};

function scopesAt(tokens, index) {
  const token = tokens.find((t) => t.startIndex <= index && index < t.endIndex);
  return token ? token.scopes : [];
}

function checkLine(grammar, line, stack, where, counts) {
  const result = grammar.tokenizeLine(line, stack);
  for (const piece of classify(line)) {
    // Every character of the piece carries the scope.
    for (let i = piece.start; i < piece.end; ++i) {
      const scopes = scopesAt(result.tokens, i);
      const expected = EXPECTED_SCOPE[piece.kind];
      const message = `${where}: '${piece.text}' (${piece.kind}) has scopes ${scopes.join(' ')}`;
      if (expected) {
        assert.ok(scopes.some((s) => s.startsWith(expected)), message);
      } else {
        assert.ok(!scopes.some((s) => s.startsWith('keyword.') || s.startsWith('constant.')), message);
      }
    }
    counts[piece.kind] = (counts[piece.kind] || 0) + 1;
  }
  return result.ruleStack;
}

async function loadGrammar(file) {
  const wasm = fs.readFileSync(require.resolve('vscode-oniguruma/release/onig.wasm')).buffer;
  await oniguruma.loadWASM(wasm);
  const registry = new vsctm.Registry({
    onigLib: Promise.resolve({
      createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
      createOnigString: (text) => new oniguruma.OnigString(text),
    }),
    loadGrammar: async (scope) =>
      scope === 'source.lancer' ? vsctm.parseRawGrammar(fs.readFileSync(file, 'utf8'), file) : null,
  });
  return registry.loadGrammar('source.lancer');
}

async function main() {
  const root = process.argv[2];
  const grammar = await loadGrammar(path.join(root, 'editors/vscode/syntaxes/lancer.tmLanguage.json'));
  const counts = {};
  const examples = fs.readdirSync(path.join(root, 'examples')).filter((f) => f.endsWith('.scn'));
  assert.ok(examples.length > 0);
  for (const example of examples) {
    const lines = fs.readFileSync(path.join(root, 'examples', example), 'utf8').split(/\r?\n/);
    let stack = vsctm.INITIAL;
    lines.forEach((line, n) => { stack = checkLine(grammar, line, stack, `${example}:${n + 1}`, counts); });
  }
  let stack = vsctm.INITIAL;
  EXTRA.forEach((line, n) => { stack = checkLine(grammar, line, stack, `extra line ${n + 1}`, counts); });
  for (const kind of ['string', 'comment', 'number', 'keyword', 'constant', 'name'])
    assert.ok(counts[kind] > 0, 'no ' + kind + ' was checked');
  console.log(`ok: ${examples.length} examples, ` + JSON.stringify(counts));
}

main().catch((error) => {
  console.error(error.message || error);
  process.exit(1);
});
