# -DMILLSIM_SANITIZE=ON: every target built with AddressSanitizer and UndefinedBehaviorSanitizer,
# any undefined behaviour fatal (docs/reliability.md, Sanitizers). Included before the targets so
# that the flags reach all of them; CI builds it in build-asan beside the release build.
option(MILLSIM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(MILLSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()
