" Vim syntax file for Lancer scenes (.scn). Copy editors/vim/ into ~/.vim/ (or add it to
" 'runtimepath').
if exists('b:current_syntax')
  finish
endif

syntax keyword lancerConditional if then else end for return
syntax keyword lancerStatement let put include
syntax keyword lancerStatement proc func nextgroup=lancerProcName skipwhite
syntax keyword lancerObject sphere plane box light camera ambient cylinder cone disc torus triangle mesh
syntax keyword lancerTransform translate rotate scale by union intersection difference
syntax keyword lancerOperatorWord and or not
syntax keyword lancerConstant true false pi
syntax keyword lancerType objet object flottant float entier int booleen bool chaine string vecteur vector
syntax keyword lancerFunction sin cos tan asin acos atan atan2 sqrt abs min max floor ceil round pow exp log dot cross normalize random noise
syntax keyword lancerProperty center radius rotation shift length kd ks phong color colour reflect intensity distance angle aperture base apex open base_radius apex_radius normal hole major minor
syntax match lancerProcName '\h\w*' contained
syntax match lancerNumber '\<\d\+\>'
syntax match lancerFloat '\<\d\+\.\d*\([eE][-+]\=\d\+\)\=\|\.\d\+\([eE][-+]\=\d\+\)\=\|\<\d\+[eE][-+]\=\d\+'
syntax region lancerString start='"' skip='\\.' end='"\|$'
syntax match lancerComment '#.*$' contains=@Spell

highlight default link lancerConditional Conditional
highlight default link lancerStatement Statement
highlight default link lancerObject Structure
highlight default link lancerTransform Keyword
highlight default link lancerOperatorWord Operator
highlight default link lancerConstant Constant
highlight default link lancerType Type
highlight default link lancerFunction Function
highlight default link lancerProperty Identifier
highlight default link lancerProcName Function
highlight default link lancerNumber Number
highlight default link lancerFloat Float
highlight default link lancerString String
highlight default link lancerComment Comment

setlocal commentstring=#\ %s
let b:current_syntax = 'lancer'
