# scripts/render-loops.py end to end: pd-tool vtk --features 1:5 on a shipped
# packing, the script renders it offscreen, and the result must be a PNG of
# the asked size with the five loop colours in it (checked by VTK's PNG reader).
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
execute_process(COMMAND "${PD_TOOL}" vtk "${NETWORK}" --features 1:5 -o "${WORK_DIR}/loops.vtp"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pd-tool vtk failed (${rc}): ${err}")
endif()
execute_process(COMMAND "${PYTHON}" "${SCRIPT}" "${WORK_DIR}/loops.vtp" "${WORK_DIR}/loops.png" --size 300
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "render-loops.py failed (${rc}): ${err}")
endif()
execute_process(COMMAND "${PYTHON}" -c "
import sys, vtk
r = vtk.vtkPNGReader(); r.SetFileName(sys.argv[1]); r.Update()
img = r.GetOutput(); dims = img.GetDimensions()
assert dims[:2] == (300, 300), dims
a = img.GetPointData().GetScalars()
colours = {tuple(int(a.GetComponent(k, c)) for c in range(3)) for k in range(a.GetNumberOfTuples())}
want = [(214, 38, 40), (30, 119, 181), (43, 160, 43), (255, 127, 12), (147, 102, 188)]
near = lambda p, q: max(abs(x - y) for x, y in zip(p, q)) <= 12
missing = [w for w in want if not any(near(w, c) for c in colours)]
assert not missing, ('loop colours not in the picture', missing)
print('ok', len(colours), 'colours')
" "${WORK_DIR}/loops.png" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the picture is not what was asked: ${out}${err}")
endif()
file(REMOVE_RECURSE "${WORK_DIR}")
