#!/bin/sh
# A real LSP client nobody here wrote: headless Neovim (its built-in vim.lsp) starts
# `lancer lsp`, opens a scene with an error, and the diagnostic it received is read back.
# usage: neovim_test.sh LANCER_BINARY
set -eu
lancer=$1
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# Line 9: the argument 2.5 is at code point 11 (as `lancer check` counts), UTF-16 unit 10 (as
# the protocol counts), byte 13 (as Neovim counts, 0-based): 'é' is 2 bytes, '球' 3.
cat > "$dir/scène.scn" <<'SCENE'
let décalage = 2.5
proc rangée(objet o, entier n)
  if n > 0 then
    put translate o by décalage, 0, 0 end
    rangée(o, n - 1)
  end
end
let 球 = sphere center 0, 0, 0 radius 1 end
rangée(球, 2.5)
put light rotation 0, 0, 0 intensity 1 end
SCENE
cat > "$dir/test.lua" <<'LUA'
local client = vim.lsp.start_client({
  name = 'lancer',
  cmd = { vim.env.LANCER_BINARY, 'lsp' },
  root_dir = vim.env.LANCER_DIR,
})
vim.lsp.buf_attach_client(0, client)
local received = vim.wait(30000, function() return #vim.diagnostic.get(0) > 0 end, 20)
local out = io.open(vim.env.LANCER_DIR .. '/diagnostics.txt', 'w')
if received then
  for _, d in ipairs(vim.diagnostic.get(0)) do
    out:write(string.format('%d:%d:%d: %s\n', d.lnum + 1, d.col, d.severity, d.message))
  end
else
  out:write('no diagnostics within 30 s\n')
end
out:close()
vim.lsp.stop_client(client)
vim.cmd('qa!')
LUA
cd "$dir"
LANCER_BINARY=$lancer LANCER_DIR=$dir XDG_CACHE_HOME=$dir XDG_STATE_HOME=$dir XDG_DATA_HOME=$dir \
  timeout 90 nvim --headless --clean -i NONE "scène.scn" -c "luafile test.lua" </dev/null >/dev/null 2>&1 || true
expected="9:13:1: argument 2 of 'rangée' must be 'entier', found 'flottant'"
actual=$(cat diagnostics.txt 2>/dev/null || echo "Neovim wrote nothing")
if [ "$actual" != "$expected" ]; then
  echo "expected: $expected"
  echo "actual:   $actual"
  exit 1
fi
echo "ok: $actual"
