'use strict';
// Starts `lancer lsp` for .scn files: diagnostics as you type, hover, go to definition,
// completion, outline. The grammar and the language configuration need no code.
const vscode = require('vscode');
const { LanguageClient } = require('vscode-languageclient/node');

let client;

function activate(context) {
  const command = vscode.workspace.getConfiguration('lancer').get('path') || 'lancer';
  client = new LanguageClient(
    'lancer',
    'Lancer',
    { command, args: ['lsp'] },
    { documentSelector: [{ scheme: 'file', language: 'lancer' }, { scheme: 'untitled', language: 'lancer' }] },
  );
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
