/* The arithmetic a dmgait task does once per control step, in C.
 *
 * At 10 ms physics steps a control step's MuJoCo calls take about 100 us, and
 * this arithmetic in Python, on Python floats, took a quarter of that
 * (docs/benchmarks.md). Each function does what its caller's docstring says
 * (`touch.FingertipTouch`, `grasp.GraspMonitor`, `hand.Hand`), in the order of
 * floating-point operations of the Python it replaced (commit c34c300), so
 * every reading and reward is the same to the bit. Arrays come in through the
 * buffer protocol (numpy's float64 and bool arrays): no numpy headers needed.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

/* Each slot of a `contact` sensor with data="found force pos": found, the
 * contact-frame force (normal first), the world position. */
#define SLOT 7

/* How get_buffer may take an array. */
enum { READ = 0, WRITE = 1, STRIDED = 2, EXACT = 4 };

/* Gets a C-contiguous buffer of `format` ('d' or '?') with at least `count`
 * items, or exactly `count` with EXACT; WRITE: writable; STRIDED: any 1-D
 * view (an action may be one). */
static int get_buffer(PyObject *object, Py_buffer *view, const char *format,
                      Py_ssize_t count, int how, const char *name) {
  int flags = PyBUF_FORMAT | (how & STRIDED ? PyBUF_STRIDES : PyBUF_C_CONTIGUOUS) |
              (how & WRITE ? PyBUF_WRITABLE : 0);
  if (PyObject_GetBuffer(object, view, flags) < 0) return -1;
  const char *got = view->format ? view->format : "B";
  if (got[0] == '<' || got[0] == '=' || got[0] == '@') got++;
  Py_ssize_t items = view->len / view->itemsize;
  if (strcmp(got, format) != 0 || (how & STRIDED && view->ndim != 1) ||
      (how & EXACT ? items != count : items < count)) {
    PyErr_Format(PyExc_ValueError,
                 "%s must be an array of %s%zd items of format '%s'%s; got "
                 "format '%s', %zd items in %d dimensions.",
                 name, how & EXACT ? "" : "at least ", count, format,
                 how & STRIDED ? " in 1 dimension" : "",
                 view->format ? view->format : "B", items, view->ndim);
    PyBuffer_Release(view);
    return -1;
  }
  return 0;
}

static int check_args(Py_ssize_t nargs, Py_ssize_t expected, const char *name) {
  if (nargs == expected) return 0;
  PyErr_Format(PyExc_TypeError, "%s takes %zd arguments; got %zd.", name,
               expected, nargs);
  return -1;
}

/* move_setpoints(action, ctrl, start, low, high, scale) -> bool
 *
 * ctrl[start + i] += scale * clip(action[i], -1, 1), then clipped to
 * [low[i], high[i]]. Returns False and writes nothing when an action is not
 * finite. */
static PyObject *move_setpoints(PyObject *self, PyObject *const *args,
                                Py_ssize_t nargs) {
  if (check_args(nargs, 6, "move_setpoints") < 0) return NULL;
  Py_buffer action, ctrl, low, high;
  if (get_buffer(args[3], &low, "d", 0, READ, "low") < 0) return NULL;
  Py_ssize_t n = low.len / low.itemsize;
  Py_ssize_t start = PyLong_AsSsize_t(args[2]);
  double scale = PyFloat_AsDouble(args[5]);
  PyObject *result = NULL;
  if (PyErr_Occurred()) goto release_low;
  if (start < 0) {
    PyErr_SetString(PyExc_ValueError, "start must not be negative.");
    goto release_low;
  }
  if (get_buffer(args[4], &high, "d", n, READ | EXACT, "high") < 0) goto release_low;
  if (get_buffer(args[0], &action, "d", n, READ | STRIDED | EXACT, "action") < 0)
    goto release_high;
  if (get_buffer(args[1], &ctrl, "d", start + n, WRITE, "ctrl") < 0) goto release_action;
  const double *lo = low.buf, *hi = high.buf;
  double *q = (double *)ctrl.buf + start;
  Py_ssize_t stride = action.strides ? action.strides[0] : action.itemsize;
  const char *a = action.buf;
  int finite = 1;
  for (Py_ssize_t i = 0; i < n; i++) finite &= isfinite(*(const double *)(a + i * stride));
  if (finite) {
    for (Py_ssize_t i = 0; i < n; i++) {
      double value = *(const double *)(a + i * stride);
      double change = value < -1.0 ? -1.0 : value > 1.0 ? 1.0 : value;
      double setpoint = q[i] + scale * change;
      q[i] = setpoint < lo[i] ? lo[i] : setpoint > hi[i] ? hi[i] : setpoint;
    }
  }
  result = PyBool_FromLong(finite);
  PyBuffer_Release(&ctrl);
release_action:
  PyBuffer_Release(&action);
release_high:
  PyBuffer_Release(&high);
release_low:
  PyBuffer_Release(&low);
  return result;
}

/* touch(sensordata, start, num_tips, dim, frame, position_noise, force_noise,
 *       positions, forces, normals)
 *
 * Per fingertip i, from its `contact` sensor of `dim` numbers at
 * sensordata[start + i * dim] and its sphere's centre (a `framepos` sensor,
 * the centres following the contact sensors): positions[i] the force-weighted
 * mean contact position, forces[i] the summed normal force, normals[i] the
 * unit normal from the centre to the position; zeros where it touches
 * nothing. `frame` is None where the hand frame is the world's, else its
 * position and row-major rotation (12 numbers); the noises are None or
 * 3n and n numbers. */
static PyObject *touch(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
  if (check_args(nargs, 10, "touch") < 0) return NULL;
  Py_ssize_t start = PyLong_AsSsize_t(args[1]);
  Py_ssize_t tips = PyLong_AsSsize_t(args[2]);
  Py_ssize_t dim = PyLong_AsSsize_t(args[3]);
  if (PyErr_Occurred()) return NULL;
  if (start < 0 || tips < 0 || dim < SLOT || dim % SLOT) {
    PyErr_SetString(PyExc_ValueError, "start and num_tips must not be negative, and dim "
                    "must be a positive multiple of 7 (found, force, position).");
    return NULL;
  }
  Py_buffer data, positions, forces, normals, frame_view, position_view, force_view;
  int has_frame = args[4] != Py_None, has_position = args[5] != Py_None,
      has_force = args[6] != Py_None;
  PyObject *result = NULL;
  if (get_buffer(args[0], &data, "d", start + (dim + 3) * tips, READ, "sensordata") < 0)
    return NULL;
  if (get_buffer(args[7], &positions, "d", 3 * tips, WRITE | EXACT, "positions") < 0)
    goto release_data;
  if (get_buffer(args[8], &forces, "d", tips, WRITE | EXACT, "forces") < 0) goto release_positions;
  if (get_buffer(args[9], &normals, "d", 3 * tips, WRITE | EXACT, "normals") < 0) goto release_forces;
  if (has_frame && get_buffer(args[4], &frame_view, "d", 12, READ | EXACT, "frame") < 0)
    goto release_normals;
  if (has_position &&
      get_buffer(args[5], &position_view, "d", 3 * tips, READ | EXACT, "position_noise") < 0)
    goto release_frame;
  if (has_force && get_buffer(args[6], &force_view, "d", tips, READ | EXACT, "force_noise") < 0)
    goto release_position;
  const double *r = (const double *)data.buf + start;
  const double *f = has_frame ? frame_view.buf : NULL;
  const double *pn = has_position ? position_view.buf : NULL;
  const double *fn = has_force ? force_view.buf : NULL;
  double *position = positions.buf, *force_out = forces.buf, *normal = normals.buf;
  Py_ssize_t slots = dim / SLOT;
  memset(position, 0, 3 * tips * sizeof(double));
  memset(force_out, 0, tips * sizeof(double));
  memset(normal, 0, 3 * tips * sizeof(double));
  for (Py_ssize_t i = 0; i < tips; i++) {
    Py_ssize_t first = i * dim;
    if (r[first] == 0.0) continue; /* Touches nothing: zeros. */
    double force, x, y, z;
    if (slots == 1 || r[first + SLOT] == 0.0) { /* One contact, the usual case. */
      force = r[first + 1];
      double w = force + 1e-12; /* As in the mean below: the same bits. */
      x = w * r[first + 4] / w;
      y = w * r[first + 5] / w;
      z = w * r[first + 6] / w;
    } else {
      double weight = 0.0;
      force = x = y = z = 0.0;
      for (Py_ssize_t slot = first; slot < first + slots * SLOT; slot += SLOT) {
        if (r[slot] == 0.0) break; /* Slots fill in order. */
        double normal_force = r[slot + 1];
        /* The tiny weight makes the mean plain while the forces are still zero. */
        double w = normal_force + 1e-12;
        force += normal_force;
        weight += w;
        x += w * r[slot + 4];
        y += w * r[slot + 5];
        z += w * r[slot + 6];
      }
      x /= weight, y /= weight, z /= weight;
    }
    if (f) { /* Force-weighted mean in the world, then into the hand frame. */
      double dx = x - f[0], dy = y - f[1], dz = z - f[2];
      const double *m = f + 3;
      x = dx * m[0] + dy * m[3] + dz * m[6];
      y = dx * m[1] + dy * m[4] + dz * m[7];
      z = dx * m[2] + dy * m[5] + dz * m[8];
    }
    if (pn) {
      x += pn[3 * i];
      y += pn[3 * i + 1];
      z += pn[3 * i + 2];
    }
    if (fn) {
      double noisy = force * (1.0 + fn[i]);
      force = noisy > 0.0 ? noisy : 0.0;
    }
    const double *centre = r + dim * tips + 3 * i;
    double nx = x - centre[0], ny = y - centre[1], nz = z - centre[2];
    double length = sqrt(nx * nx + ny * ny + nz * nz);
    if (1e-12 > length) length = 1e-12;
    position[3 * i] = x, position[3 * i + 1] = y, position[3 * i + 2] = z;
    force_out[i] = force;
    normal[3 * i] = nx / length, normal[3 * i + 1] = ny / length, normal[3 * i + 2] = nz / length;
  }
  result = Py_NewRef(Py_None);
  if (has_force) PyBuffer_Release(&force_view);
release_position:
  if (has_position) PyBuffer_Release(&position_view);
release_frame:
  if (has_frame) PyBuffer_Release(&frame_view);
release_normals:
  PyBuffer_Release(&normals);
release_forces:
  PyBuffer_Release(&forces);
release_positions:
  PyBuffer_Release(&positions);
release_data:
  PyBuffer_Release(&data);
  return result;
}

/* grasp(sensordata, start, num_tips, centre_x, centre_y, centre_z,
 *       drop_distance_squared, angular_velocity, touching)
 *     -> (num_contacts, other_hand_contact, dropped, depth)
 *
 * From the grasp sensors at sensordata[start:]: the object's position (3) and
 * angular velocity (3), one contact count per fingertip, then the counts of
 * the hand's subtree, the palm and anything. Writes the angular velocity and
 * whether each fingertip touches into the given float64 and bool arrays. */
static PyObject *grasp(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
  if (check_args(nargs, 9, "grasp") < 0) return NULL;
  Py_ssize_t start = PyLong_AsSsize_t(args[1]);
  Py_ssize_t tips = PyLong_AsSsize_t(args[2]);
  double cx = PyFloat_AsDouble(args[3]), cy = PyFloat_AsDouble(args[4]),
         cz = PyFloat_AsDouble(args[5]), reach_squared = PyFloat_AsDouble(args[6]);
  if (PyErr_Occurred()) return NULL;
  if (start < 0 || tips < 0) {
    PyErr_SetString(PyExc_ValueError, "start and num_tips must not be negative.");
    return NULL;
  }
  Py_buffer data, velocity, touching;
  PyObject *result = NULL;
  if (get_buffer(args[0], &data, "d", start + 9 + tips, READ, "sensordata") < 0)
    return NULL;
  if (get_buffer(args[7], &velocity, "d", 3, WRITE | EXACT, "angular_velocity") < 0)
    goto release_data;
  if (get_buffer(args[8], &touching, "?", tips, WRITE | EXACT, "touching") < 0)
    goto release_velocity;
  const double *r = (const double *)data.buf + start;
  double x = r[0] - cx, y = r[1] - cy, z = r[2] - cz;
  memcpy(velocity.buf, r + 3, 3 * sizeof(double));
  long num_contacts = 0;
  for (Py_ssize_t i = 0; i < tips; i++) {
    ((char *)touching.buf)[i] = r[6 + i] > 0.0;
    num_contacts += r[6 + i] != 0.0;
  }
  double hand = r[6 + tips], palm = r[7 + tips], total = r[8 + tips];
  int dropped = palm > 0.0 || total > hand || x * x + y * y + z * z > reach_squared;
  result = Py_BuildValue("(lNNd)", num_contacts,
                         PyBool_FromLong(hand > (double)num_contacts),
                         PyBool_FromLong(dropped), -z > 0.0 ? -z : 0.0);
  PyBuffer_Release(&touching);
release_velocity:
  PyBuffer_Release(&velocity);
release_data:
  PyBuffer_Release(&data);
  return result;
}

static PyMethodDef methods[] = {
    {"move_setpoints", (PyCFunction)(void (*)(void))move_setpoints, METH_FASTCALL,
     "Moves the set-points by the clipped, scaled action; False if it is not finite."},
    {"touch", (PyCFunction)(void (*)(void))touch, METH_FASTCALL,
     "Fingertip contact positions, normal forces and normals from the contact sensors."},
    {"grasp", (PyCFunction)(void (*)(void))grasp, METH_FASTCALL,
     "The grasp state's numbers from the object's sensors."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {
    .m_base = PyModuleDef_HEAD_INIT,
    .m_name = "_control_step",
    .m_doc = "The arithmetic a dmgait task does once per control step, in C.",
    .m_size = -1,
    .m_methods = methods,
};

PyMODINIT_FUNC PyInit__control_step(void) { return PyModule_Create(&module); }
