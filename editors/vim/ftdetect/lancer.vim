" Lancer scene files.
autocmd BufRead,BufNewFile *.scn setfiletype lancer
