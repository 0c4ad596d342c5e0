# Runs one strata-view test under a virtual X server (xvfb-run -a) with lavapipe:
#   cmake -DMODE=match|switch|lifecycle -DVIEWER=... -DVKBENCH=... -DXVFB_RUN=... -DSRC=... -DOUT=... -P this
# match: the screenshot after a scripted camera move and a method switch (the M key) equals,
#        byte for byte, the PNG vkbench --png renders offscreen for the camera the viewer ends
#        on, for three method / effect pairs.
# panel: the Dear ImGui panel is drawn, over a frame equal to vkbench's (the README's image).
# switch: methods and effects switched at runtime, validation on, no leak (the viewer fails
#         on either) and the previous methods' resources counted as freed.
# lifecycle: resize to 1x1 and back, minimise and restore, close with a frame in flight.
if(NOT XVFB_RUN)
  message("SKIP: xvfb-run is not installed (Debian: xvfb, xauth; tools/setup/deps.sh installs them)")
  return()
endif()
file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})

function(run_checked what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${what}: exit ${rc}\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (exit ${rc})")
  endif()
  set(LAST_OUTPUT "${out}${err}" PARENT_SCOPE)
endfunction()

set(XVFB ${XVFB_RUN} -a -s "-screen 0 1024x768x24")
set(SIZE 160x120)
set(SCENE builtin:threecubes)

if(MODE STREQUAL "match")
  # Method and effect pairs: an A-buffer, a coplanarity-aware peeling method with the heat
  # map, a k+-buffer with the coplanarity detector.
  foreach(pair "ab_linked|oit" "f2b_2p|heat:4" "kplus_heap|coplanar")
    string(REPLACE "|" ";" pair "${pair}")
    list(GET pair 0 method)
    list(GET pair 1 effect)
    set(dir ${OUT}/${method})
    run_checked("strata-view ${method} ${effect}" ${XVFB} ${VIEWER} ${SCENE} --size ${SIZE} --methods zbuffer,${method}
                --effect ${effect} --validation --no-accuracy --no-ui --script ${SRC}/match_script.txt
                --screenshot ${dir}/view.png --camera-out ${dir}/camera.txt)
    file(READ ${dir}/camera.txt camera)
    message("camera: ${camera}")
    run_checked("vkbench" ${VKBENCH} --scene ${SCENE} --size ${SIZE} --methods ${method} --effect ${effect}
                --camera @${dir}/camera.txt --png ${dir}/vkbench --frames 1 --warmup 0 --no-accuracy --validation)
    run_checked("vkbench (scene camera)" ${VKBENCH} --scene ${SCENE} --size ${SIZE} --methods ${method}
                --effect ${effect} --png ${dir}/unmoved --frames 1 --warmup 0 --no-accuracy --validation)
    file(GLOB offscreen ${dir}/vkbench/*_${method}.png)
    file(GLOB unmoved ${dir}/unmoved/*_${method}.png)
    if(NOT offscreen OR NOT unmoved)
      message(FATAL_ERROR "vkbench wrote no *_${method}.png")
    endif()
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${dir}/view.png ${offscreen} RESULT_VARIABLE differ)
    if(differ)
      message(FATAL_ERROR "the viewer's screenshot ${dir}/view.png differs from vkbench's ${offscreen}")
    endif()
    # The camera move matters: the scene's own camera gives another image.
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${dir}/view.png ${unmoved} RESULT_VARIABLE moved)
    if(NOT moved)
      message(FATAL_ERROR "the scripted camera move left the ${method} frame unchanged")
    endif()
    message("${method} ${effect}: the screenshot equals vkbench's frame for the same camera")
  endforeach()
elseif(MODE STREQUAL "trim")
  # Trim / CSG effects chosen in a script (effect, param): the screenshot equals vkbench
  # --effect ... --png for the camera and clip plane the viewer ends on (it prints the plane).
  foreach(case "builtin:selfcross|ab_linked|trim:border|frames 1" "builtin:selfcross|trim_f2b|trim:border|frames 1"
               "builtin:cubeminus|ab_linked|csg|param cap 1,param clip-offset 0.1")
    string(REPLACE "|" ";" case "${case}")
    list(GET case 0 scene)
    list(GET case 1 method)
    list(GET case 2 effect)
    list(GET case 3 extra)
    string(REPLACE ":" "_" tag "${method}_${effect}")
    set(dir ${OUT}/${tag})
    file(MAKE_DIRECTORY ${dir})
    file(READ ${SRC}/trim_script.txt script)
    string(REPLACE "," "\n" extra "${extra}")
    file(WRITE ${dir}/script.txt "${script}effect ${effect}\n${extra}\nframes 1\nkey M\nframes 2\n")
    run_checked("strata-view ${scene} ${method} ${effect}" ${XVFB} ${VIEWER} ${scene} --size ${SIZE}
                --methods zbuffer,${method} --validation --no-accuracy --no-ui --script ${dir}/script.txt
                --screenshot ${dir}/view.png --camera-out ${dir}/camera.txt)
    string(REGEX REPLACE ":.*" "" ename "${effect}")
    if(NOT LAST_OUTPUT MATCHES "built ${method} \\([^)]*, effect ${ename}\\)")
      message(FATAL_ERROR "${method} was not built with the ${ename} effect")
    endif()
    set(clip)
    # The last plane the viewer printed (with the offset applied), as vkbench --clip reads it.
    string(REGEX MATCHALL "${ename}: rules [a-z,]+, clip [^\n]*" planes "${LAST_OUTPUT}")
    list(GET planes -1 plane)
    message("plane: ${plane}")
    if(NOT plane MATCHES "clip off" AND plane MATCHES "clip ([-+0-9.e,]+)( cap)?$")
      set(clip --clip ${CMAKE_MATCH_1})
      if(CMAKE_MATCH_2)
        list(APPEND clip --cap)
      endif()
    endif()
    run_checked("vkbench" ${VKBENCH} --scene ${scene} --size ${SIZE} --methods ${method} --effect ${effect} ${clip}
                --camera @${dir}/camera.txt --png ${dir}/vkbench --frames 1 --warmup 0 --no-accuracy --validation)
    file(GLOB offscreen ${dir}/vkbench/*_${method}.png)
    if(NOT offscreen)
      message(FATAL_ERROR "vkbench wrote no *_${method}.png")
    endif()
    execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${dir}/view.png ${offscreen} RESULT_VARIABLE differ)
    if(differ)
      message(FATAL_ERROR "the viewer's screenshot ${dir}/view.png differs from vkbench's ${offscreen}")
    endif()
    message("${scene} ${method} ${effect}: the screenshot equals vkbench's frame")
  endforeach()
  # The clip offset and the cap change the cubeminus frame (the controls act).
  run_checked("vkbench (scene plane)" ${VKBENCH} --scene builtin:cubeminus --size ${SIZE} --methods ab_linked
              --effect csg --camera @${OUT}/ab_linked_csg/camera.txt --png ${OUT}/scene_plane --frames 1 --warmup 0
              --no-accuracy --validation)
  file(GLOB scene_plane ${OUT}/scene_plane/*_ab_linked.png)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/ab_linked_csg/view.png ${scene_plane}
                  RESULT_VARIABLE moved)
  if(NOT moved)
    message(FATAL_ERROR "param clip-offset 0.1 left the cubeminus frame unchanged")
  endif()
elseif(MODE STREQUAL "trimswitch")
  run_checked("strata-view" ${XVFB} ${VIEWER} builtin:selfcross --size ${SIZE} --methods ab_linked,zbuffer,ab_fixed
              --validation --stats --script ${SRC}/trim_switch_script.txt)
  if(NOT LAST_OUTPUT MATCHES "strata-view: zbuffer: no trim variant")
    message(FATAL_ERROR "zbuffer under the trim effect was not refused with its reason")
  endif()
  # selfcross has no CSG expression: csg is refused with that reason, the method kept.
  if(NOT LAST_OUTPUT MATCHES "csg: the scene has no 'csg' expression")
    message(FATAL_ERROR "csg on a scene without an expression was not refused with its reason")
  endif()
  foreach(e trim collide)
    if(NOT LAST_OUTPUT MATCHES "built [a-z_0-9]+ \\([^)]*, effect ${e}\\)")
      message(FATAL_ERROR "no method was built with the ${e} effect")
    endif()
  endforeach()
  foreach(m ab_linked trim_f2b ab_fixed)
    if(NOT LAST_OUTPUT MATCHES "released ${m}: [0-9]+ buffers, [0-9]+ images, [1-9][0-9]* B freed")
      message(FATAL_ERROR "no release of ${m}'s resources was counted")
    endif()
  endforeach()
  if(LAST_OUTPUT MATCHES "leak")
    message(FATAL_ERROR "a leak was reported")
  endif()
elseif(MODE STREQUAL "panel")
  # The Dear ImGui panel over the default scene (the README's screenshot), and the same run
  # without it: the panel is drawn (the images differ) and the frame under it is vkbench's.
  set(args builtin:default --size 640x480 --methods kplus_array --validation --script ${SRC}/orbit_script.txt
      --frames 12)
  run_checked("strata-view (panel)" ${XVFB} ${VIEWER} ${args} --screenshot ${OUT}/panel.png)
  run_checked("strata-view (no panel)" ${XVFB} ${VIEWER} ${args} --no-ui --screenshot ${OUT}/frame.png
              --camera-out ${OUT}/camera.txt)
  run_checked("vkbench" ${VKBENCH} --scene builtin:default --size 640x480 --methods ab_linked
              --camera @${OUT}/camera.txt --png ${OUT}/vkbench --frames 1 --warmup 0 --no-accuracy --validation)
  file(GLOB offscreen ${OUT}/vkbench/*_ab_linked.png)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/frame.png ${offscreen} RESULT_VARIABLE differ)
  if(differ)
    message(FATAL_ERROR "the viewer's frame ${OUT}/frame.png differs from vkbench's ${offscreen}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT}/frame.png ${OUT}/panel.png RESULT_VARIABLE drawn)
  if(IMGUI AND NOT drawn)
    message(FATAL_ERROR "the panel left the frame unchanged")
  elseif(NOT IMGUI AND drawn)
    message(FATAL_ERROR "without Dear ImGui the two runs must give the same frame")
  endif()
elseif(MODE STREQUAL "anim")
  if(NOT EXISTS ${DATA}/anim/cylinder)
    message("SKIP: ${DATA}/anim/cylinder is missing (the shared data)")
    return()
  endif()
  run_checked("strata-view" ${XVFB} ${VIEWER} --anim ${DATA}/anim/cylinder --bones 4 --size ${SIZE} --methods ab_linked
              --validation --stats --script ${SRC}/anim_script.txt)
  # 4 poses: played to 2, paused, stepped to 3 and back to 2, played on to 0.
  if(NOT LAST_OUTPUT MATCHES "overlay: ab_linked \\| oit \\| pose 0/4 > \\| [0-9.]+ ms GPU \\| skin ")
    message(FATAL_ERROR "the animation did not end on pose 0 of 4 with the skinning pass in the frame")
  endif()
elseif(MODE STREQUAL "switch")
  run_checked("strata-view" ${XVFB} ${VIEWER} ${SCENE} --size ${SIZE} --methods ab_linked --validation --stats
              --script ${SRC}/switch_script.txt)
  # Every switch released the previous method's buffers and images (counted, not assumed).
  foreach(m ab_linked zbuffer ab_fixed ab_prefix kplus_array f2b sbuffer)
    if(NOT LAST_OUTPUT MATCHES "released ${m}: [0-9]+ buffers, [0-9]+ images, [1-9][0-9]* B freed")
      message(FATAL_ERROR "no release of ${m}'s resources was counted")
    endif()
  endforeach()
  if(LAST_OUTPUT MATCHES "leak")
    message(FATAL_ERROR "a leak was reported")
  endif()
elseif(MODE STREQUAL "lifecycle")
  run_checked("strata-view" ${XVFB} ${VIEWER} ${SCENE} --size ${SIZE} --methods ab_fixed --validation
              --script ${SRC}/lifecycle_script.txt)
  if(NOT LAST_OUTPUT MATCHES "swapchain 1x1")
    message(FATAL_ERROR "the swapchain was never 1x1")
  endif()
  if(NOT LAST_OUTPUT MATCHES "swapchain 200x150")
    message(FATAL_ERROR "the swapchain did not come back to 200x150")
  endif()
  if(NOT LAST_OUTPUT MATCHES "window closed")
    message(FATAL_ERROR "the window did not close mid-run")
  endif()
else()
  message(FATAL_ERROR "unknown MODE '${MODE}'")
endif()
