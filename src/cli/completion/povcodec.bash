# bash completion for povcodec (installed as share/bash-completion/completions/povcodec).
# Everything it offers is read, at each completion, from the --help of the povcodec being
# completed (the word typed, so ./build/povcodec completes from that build): the commands from
# `povcodec --help`, a command's options and their choices from `povcodec CMD --help`
# (`--to legacy|fs264|...`), so it cannot drift from the options it completes. A value
# without choices, and every other word, completes as a file name.

# Prints the option names of the help text on stdin, one a line; with an option name as $1,
# prints instead the choices of that option's value ("-" for a flag, nothing for a free value).
_povcodec_options() {
  local want=${1-} line names value n
  while IFS= read -r line; do
    # The option lines: two spaces, the names ("-o, --output-dir"), then one space and the
    # value's name (FILE, N, or its choices "text|csv|json"), or two or more spaces and the
    # description, or the end of the line (a flag).
    [[ $line =~ ^\ \ (-[^\ ,]+(,\ -[^\ ,]+)*)(\ ([^\ ]+))? ]] || continue
    names=${BASH_REMATCH[1]//,/} value=${BASH_REMATCH[4]}
    if [[ -z $want ]]; then
      printf '%s\n' $names
      continue
    fi
    for n in $names; do
      [[ $n == "$want" ]] || continue
      if [[ -z $value ]]; then
        echo -
      elif [[ $value == *\|* ]]; then
        value=${value%...}  # a repeatable choice ("legacy|fs264...")
        printf '%s\n' ${value//|/ }
      fi
      return 0
    done
  done
  return 0
}

_povcodec() {
  local prog=${COMP_WORDS[0]} cur=${COMP_WORDS[COMP_CWORD]} prev= cmd= i help values
  ((COMP_CWORD > 0)) && prev=${COMP_WORDS[COMP_CWORD - 1]}
  # "--to=fs" splits at the "=" (COMP_WORDBREAKS): complete the value of the option before it.
  if [[ $cur == = ]]; then
    prev=${COMP_WORDS[COMP_CWORD - 1]} cur=
  elif [[ $prev == = ]] && ((COMP_CWORD > 1)); then
    prev=${COMP_WORDS[COMP_CWORD - 2]}
  fi
  for ((i = 1; i < COMP_CWORD; i++)); do
    if [[ ${COMP_WORDS[i]} != -* ]]; then
      cmd=${COMP_WORDS[i]}
      break
    fi
  done
  COMPREPLY=()

  if [[ -z $cmd ]]; then
    help=$("$prog" --help 2>/dev/null) || return 0
    if [[ $cur == -* ]]; then
      mapfile -t COMPREPLY < <(compgen -W "$(_povcodec_options <<<"$help")" -- "$cur")
    else
      # The command names: the two-space-indented words of the Commands section.
      values=$(awk '/^[A-Za-z].*:$/ { on = ($0 ~ /^Commands:/); next }
                    on && /^  [a-z]/ { print $1 }' <<<"$help")
      mapfile -t COMPREPLY < <(compgen -W "$values" -- "$cur")
    fi
    return 0
  fi

  help=$("$prog" "$cmd" --help 2>/dev/null) || return 0
  if [[ $prev == -* ]]; then
    values=$(_povcodec_options "$prev" <<<"$help")
    if [[ -n $values && $values != - ]]; then
      mapfile -t COMPREPLY < <(compgen -W "$values" -- "$cur")
      return 0
    fi
    if [[ $prev == --codecs ]]; then  # the codec registry's names, from bench --list
      values=$("$prog" bench --list 2>/dev/null)
      local done=
      [[ $cur == *,* ]] && done=${cur%,*},  # a comma-separated list: complete its last name
      mapfile -t COMPREPLY < <(compgen -W "$values" -- "${cur##*,}")
      COMPREPLY=("${COMPREPLY[@]/#/$done}")
      return 0
    fi
    if [[ -z $values ]] && _povcodec_options <<<"$help" | grep -qxF -- "$prev"; then
      _povcodec_files "$cur"  # an option's free value: a file name, mostly
      return 0
    fi
  fi
  if [[ $cur == -* ]]; then
    mapfile -t COMPREPLY < <(compgen -W "$(_povcodec_options <<<"$help")" -- "$cur")
    return 0
  fi
  # A positional with choices (scheme SCHEME): its "Arguments:" line lists them in words
  # ("legacy, fs264, oct24, tuned16 or tuned16-v1").
  values=$(awk '/^Arguments:/ { on = 1; next } /^[A-Za-z].*:$/ { on = 0 }
                on && /^  [A-Z]/ { sub(/^  [^ ]+ +/, "")
                  if ($0 ~ /^[a-z0-9-]+(, [a-z0-9-]+)* or [a-z0-9-]+$/) { gsub(/,| or/, ""); print } }' \
             <<<"$help" | tr ' ' '\n')
  if [[ -n $values ]]; then
    mapfile -t COMPREPLY < <(compgen -W "$values" -- "$cur")
    return 0
  fi
  _povcodec_files "$cur"
}

_povcodec_files() {
  compopt -o filenames 2>/dev/null || :  # fails outside a completion (a test calling _povcodec)
  mapfile -t COMPREPLY < <(compgen -f -- "$1")
}

complete -F _povcodec povcodec
