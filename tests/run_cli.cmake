cmake_minimum_required(VERSION 3.16)
# The command line (apps/simcar/main.cpp, CLI11): -DCASE=... picks one check.
#   help       `simcar run --help` exits 0 naming --out; `simcar defaults --help` prints help, not JSON;
#              `simcar help study` is `simcar study --help`
#   version    `simcar version` prints what `simcar --version` prints
#   out_equals `--out=DIR` writes into DIR as `--out DIR` does
#   precision  `run --precision 3`: every number of timeseries.csv has at most 3 significant digits,
#              and some have 3 (needs RunOptions::precision honoured by the recorder); `study
#              --precision 4` writes its runs so, and a resume at another precision reruns them
#   failed_run a failed run prints the measures before the failure and names the full model
function(simcar_cli)
  execute_process(COMMAND "${SIMCAR}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(rc "${rc}" PARENT_SCOPE)
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()
function(expect what)
  if(NOT (${ARGN}))
    message(FATAL_ERROR "${what}\n  exit ${rc}\n  stdout: ${out}\n  stderr: ${err}")
  endif()
endfunction()

if(CASE STREQUAL "help")
  foreach(cmd run study limit curve envelope modes track-check contact-table verdicts defaults schema channels
          parameters check version)
    simcar_cli(${cmd} --help)
    expect("simcar ${cmd} --help: exit 0 with its usage on stdout" rc EQUAL 0 AND out MATCHES "simcar ${cmd}")
    expect("simcar ${cmd} --help: not JSON" NOT out MATCHES "^[ \n]*{")
  endforeach()
  simcar_cli(run --help)
  expect("simcar run --help names --out, --set, --precision"
         out MATCHES "--out DIR" AND out MATCHES "--set" AND out MATCHES "--precision")
  simcar_cli(--help)
  expect("simcar --help lists the commands" rc EQUAL 0 AND out MATCHES "envelope" AND out MATCHES "track-check")
  simcar_cli(help study)
  expect("simcar help study is study's help" rc EQUAL 0 AND out MATCHES "--shard")
elseif(CASE STREQUAL "version")
  simcar_cli(--version)
  set(flag "${out}")
  expect("simcar --version" rc EQUAL 0 AND out MATCHES "^simcar [0-9]+\\.[0-9]+")
  simcar_cli(version)
  expect("simcar version prints what --version prints" rc EQUAL 0 AND out STREQUAL flag)
elseif(CASE STREQUAL "out_equals")
  file(REMOVE_RECURSE "${OUT_DIR}")
  simcar_cli(track-check --class 3 --out=${OUT_DIR})
  expect("simcar track-check --out=DIR" rc EQUAL 0 AND EXISTS "${OUT_DIR}/exceptions.json")
  simcar_cli(modes --speed-range=15:15 --out=${OUT_DIR}/modes)
  expect("simcar modes --speed-range=A:B --out=DIR" rc EQUAL 0 AND EXISTS "${OUT_DIR}/modes/modes.json")
elseif(CASE STREQUAL "precision")
  # every number of the first `max_lines` rows of `file` has at most `p` significant digits, and
  # some have `p`
  function(expect_digits file p max_lines)
    file(STRINGS "${file}" lines)
    list(REMOVE_AT lines 0)  # the header
    list(LENGTH lines n)
    if(n GREATER max_lines)
      list(SUBLIST lines 0 ${max_lines} lines)
    endif()
    set(full 0)
    foreach(line IN LISTS lines)
      string(REPLACE "," ";" numbers "${line}")
      foreach(n IN LISTS numbers)
        # the digits of the mantissa, without sign, point, exponent and leading zeros
        string(REGEX REPLACE "[eE].*$" "" m "${n}")
        string(REGEX REPLACE "[-+.]" "" m "${m}")
        string(REGEX REPLACE "^0+" "" m "${m}")
        string(REGEX REPLACE "0+$" "" m "${m}")  # %g drops trailing zeros; 1.20 is 3 digits written 1.2
        string(LENGTH "${m}" digits)
        expect("${file}: '${n}' has ${digits} significant digits, more than ${p}" digits LESS_EQUAL ${p})
        if(digits EQUAL p)
          math(EXPR full "${full} + 1")
        endif()
      endforeach()
    endforeach()
    expect("${file}: no number with ${p} significant digits" full GREATER 0)
  endfunction()
  file(REMOVE_RECURSE "${OUT_DIR}")
  simcar_cli(run --precision 3 --output-interval 10ft --channels axle1_left_lateral_force_lbf,body_roll_deg
             --out ${OUT_DIR})
  expect("simcar run --precision 3" rc EQUAL 0 AND EXISTS "${OUT_DIR}/timeseries.csv")
  expect_digits("${OUT_DIR}/timeseries.csv" 3 100000)
  # a study's runs at the study's --precision; a resume at another precision runs them again
  file(WRITE "${OUT_DIR}/study.json" [[{"name": "p", "runs": [{"id": "a", "set": {"track.perturbed_rail_lengths": 1}}]}]])
  simcar_cli(study "${OUT_DIR}/study.json" --precision 4 --jobs 1 --out "${OUT_DIR}/study")
  expect("simcar study --precision 4" rc EQUAL 0 AND EXISTS "${OUT_DIR}/study/runs/a/timeseries.csv")
  expect_digits("${OUT_DIR}/study/runs/a/timeseries.csv" 4 20)
  simcar_cli(study "${OUT_DIR}/study.json" --precision 4 --resume --jobs 1 --out "${OUT_DIR}/study")
  expect("simcar study --resume at the same precision reuses the run" rc EQUAL 0 AND out MATCHES "reused 1 of 1 runs")
  simcar_cli(study "${OUT_DIR}/study.json" --resume --jobs 1 --out "${OUT_DIR}/study")
  expect("simcar study --resume at another precision reruns the run" rc EQUAL 0 AND out MATCHES "reused 0 of 1 runs")
  expect_digits("${OUT_DIR}/study/runs/a/timeseries.csv" 6 20)
  simcar_cli(study "${OUT_DIR}/study.json" --precision 4 --shard 1/1 --out "${OUT_DIR}/parts")
  expect("simcar study --shard 1/1 --precision 4" rc EQUAL 0)
  simcar_cli(study "${OUT_DIR}/study.json" --merge --out "${OUT_DIR}/parts")
  expect("a merge at another precision refuses the part, naming --precision" rc EQUAL 2 AND err MATCHES "--precision")
  simcar_cli(study "${OUT_DIR}/study.json" --merge --precision 4 --out "${OUT_DIR}/parts")
  expect("a merge at the part's precision" rc EQUAL 0)
  simcar_cli(study "${OUT_DIR}/study.json" --precision 18 --out "${OUT_DIR}/study")
  expect("simcar study --precision 18 is refused, naming the option" rc EQUAL 2 AND err MATCHES "--precision")
elseif(CASE STREQUAL "failed_run")
  # a run that fails (exit 3) shows the measures of the steps before the failure and, on the
  # reduced model, what to use instead
  # T/33 (100 mph) at a tolerance of 1e-5: the reduced model is indeterminate there (docs/reproduction.md)
  simcar_cli(run "${CMAKE_CURRENT_LIST_DIR}/../examples/scenarios/report/T-33.json" --set tolerance=1e-5
             --out "${OUT_DIR}/failed")
  expect("a failed run: exit 3, the measures before the failure, the full model named"
         rc EQUAL 3 AND out MATCHES "measures over the steps before the failure" AND out MATCHES "rail_climb"
         AND out MATCHES "full-implicit" AND err MATCHES "the run failed")
else()
  message(FATAL_ERROR "unknown CASE '${CASE}'")
endif()
