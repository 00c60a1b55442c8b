/* urdf_reader.cpp - occ_read_urdf: a URDF file with occ: extensions -> occ_model_desc.
 *
 * The only C++ in src/model. Four steps: read the file; parse it with TinyXML (malformed XML
 * -> file:line:col); walk the document ourselves and check every rule of docs/formats.md
 * section 1 with line numbers (urdfdom reports no lines and accepts some things occusim
 * must not, e.g. a link without <inertial>); then parse the same text with urdfdom and take
 * the standard data from its ModelInterface, adding the occ: extensions from our own walk.
 * Errors are values: every failure ends in one line "FILE:LINE: ELEMENT 'NAME': RULE". */
#include "model/model_desc.h"

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <console_bridge/console.h>
#include <sys/stat.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <vector>

namespace {

const char *const kOccNamespace = "https://occusim.org/ns/1";

/* ---- what the walk collects (standard data comes later from urdfdom) ---- */

struct GeomX {
    int line = 0;
    std::string name; /* the name attribute; empty when absent */
    bool capsule = false;
    bool mesh = false;
    std::string mesh_path;
    std::vector<double> vertices; /* 3 per vertex, mesh scale applied */
    std::vector<int> triangles;   /* 3 per triangle */
};

struct LinkX {
    std::string name;
    int line = 0;
    int parent_joint = -1; /* index into joints, -1 for the root */
    std::vector<GeomX> geoms;
};

struct PassiveX {
    occ_passive_desc d{};
    std::vector<double> points; /* 2 per curve point */
};

enum class Ext { None, Spherical, Bushing };

struct JointX {
    std::string name, type, parent, child;
    int line = 0;
    int parent_link = -1, child_link = -1;
    Ext ext = Ext::None;
    std::string order; /* spherical/bushing rotation order */
    std::vector<PassiveX> passive;
};

struct PointX {
    occ_point_desc d{};
};

struct MuscleX {
    occ_muscle_desc d{}; /* d.via stays NULL here; the vias are in via */
    std::vector<occ_via_desc> via;
};

/* ---- small helpers ---- */

std::string quoted(const std::string &s) { return "'" + s + "'"; }

std::string tag_of(const TiXmlElement *el) { return "<" + std::string(el->Value()) + ">"; }

/* An attribute value shortened for a message, so that a huge garbage value stays one line. */
std::string shown(const char *value)
{
    std::string s = value ? value : "";
    if (s.size() > 60) s = s.substr(0, 57) + "...";
    return quoted(s);
}

std::string fmt_num(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

bool is_xml_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::vector<std::string> split_ws(const char *s)
{
    std::vector<std::string> out;
    std::string cur;
    for (; *s; ++s) {
        if (is_xml_space(*s)) {
            if (!cur.empty()) out.push_back(cur);
            cur.clear();
        } else {
            cur += *s;
        }
    }
    if (!cur.empty()) out.push_back(cur);
    return out;
}

/* One finite number, the whole token, in the C locale whatever the process locale is
 * (from_chars never looks at it); a leading '+' is allowed as in strtod. */
bool parse_finite(const std::string &tok, double *out)
{
    const char *b = tok.data(), *e = b + tok.size();
    if (b != e && *b == '+') {
        ++b;
        if (b != e && *b == '-') return false;
    }
    if (b == e) return false;
    auto r = std::from_chars(b, e, *out, std::chars_format::general);
    return r.ec == std::errc() && r.ptr == e && std::isfinite(*out);
}

/* Folder of a path as given, with its trailing '/', or "" for a bare file name. */
std::string folder_of(const std::string &path)
{
    size_t slash = path.rfind('/');
    return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

/* Eigenvalues of the symmetric matrix [ixx ixy ixz; ixy iyy iyz; ixz iyz izz], ascending.
 * Cyclic Jacobi: for 3x3 it converges to full precision in a handful of sweeps. */
void sym3_eigenvalues(const double in[6], double ev[3])
{
    double a[3][3] = {{in[0], in[1], in[2]}, {in[1], in[3], in[4]}, {in[2], in[4], in[5]}};
    for (int sweep = 0; sweep < 60; ++sweep) {
        double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        if (off == 0.0) break;
        for (int p = 0; p < 2; ++p) {
            for (int q = p + 1; q < 3; ++q) {
                double apq = a[p][q];
                if (apq == 0.0) continue;
                double theta = (a[q][q] - a[p][p]) / (2.0 * apq);
                /* the smaller rotation angle; for huge theta, t ~ 1/(2 theta) avoids overflow */
                double t = std::fabs(theta) > 1e150
                               ? 0.5 / theta
                               : (theta >= 0 ? 1.0 : -1.0) /
                                     (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
                double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
                a[p][p] -= t * apq;
                a[q][q] += t * apq;
                a[p][q] = a[q][p] = 0.0;
                int r = 3 - p - q;
                double arp = a[r][p], arq = a[r][q];
                a[r][p] = a[p][r] = c * arp - s * arq;
                a[r][q] = a[q][r] = s * arp + c * arq;
            }
        }
    }
    ev[0] = a[0][0], ev[1] = a[1][1], ev[2] = a[2][2];
    for (int i = 0; i < 2; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (ev[j] < ev[i]) std::swap(ev[i], ev[j]);
}

/* URDF roll-pitch-yaw (R = Rz(yaw) Ry(pitch) Rx(roll)) of urdfdom's quaternion. Not
 * urdf::Rotation::getRPY: it snaps pitch to +-pi/2 anywhere within 0.0045 rad of it. */
void quat_to_rpy(const urdf::Rotation &q, double rpy[3])
{
    double x = q.x, y = q.y, z = q.z, w = q.w;
    double r00 = 1 - 2 * (y * y + z * z), r10 = 2 * (x * y + w * z), r20 = 2 * (x * z - w * y);
    double r21 = 2 * (y * z + w * x), r22 = 1 - 2 * (x * x + y * y);
    double r01 = 2 * (x * y - w * z), r11 = 1 - 2 * (x * x + z * z);
    double c = std::hypot(r00, r10);
    rpy[1] = std::atan2(-r20, c);
    if (c > 1e-12) {
        rpy[0] = std::atan2(r21, r22);
        rpy[2] = std::atan2(r10, r00);
    } else { /* gimbal lock: only roll -+ yaw is defined; put it all in yaw */
        rpy[0] = 0.0;
        rpy[2] = std::atan2(-r01, r11);
    }
}

void pose_from(const urdf::Pose &p, occ_pose_desc *out)
{
    out->xyz[0] = p.position.x, out->xyz[1] = p.position.y, out->xyz[2] = p.position.z;
    quat_to_rpy(p.rotation, out->rpy);
    for (double &a : out->rpy) a += 0.0; /* -0 (from atan2 of -0) reads as 0 */
}

void copy_name(char *dst, size_t cap, const std::string &src)
{
    std::snprintf(dst, cap, "%s", src.c_str());
}

/* ---- muscle parameters: attribute name -> field of occ_muscle_params ---- */

/* A number attribute of <occ:muscle> or of one of its curve elements, and where it goes. The
 * attribute names are the field names of muscle.h (OpenSim's property names). */
struct ParamAttr {
    const char *name;
    size_t offset; /* of the double in occ_muscle_params */
};

/* {"field", offset}: the attribute is named by the field itself, so the two cannot differ. */
#define OCC_MUSCLE_FIELD(field) {#field, offsetof(occ_muscle_params, field)}
#define OCC_CURVE_FIELD(member, type, field) \
    {#field, offsetof(occ_muscle_params, member) + offsetof(type, field)}
#define AFL(field) OCC_CURVE_FIELD(afl, occ_afl_params, field)
#define FV(field) OCC_CURVE_FIELD(fv, occ_fv_params, field)
#define FPE(field) OCC_CURVE_FIELD(fpe, occ_fpe_params, field)
#define TFL(field) OCC_CURVE_FIELD(tfl, occ_tfl_params, field)

/* <occ:muscle>'s numbers; the first kRequiredMuscleAttrs are required. pennation_angle is the
 * one attribute not named as its field (pennation_angle_at_optimal). */
const std::vector<ParamAttr> &muscle_attrs()
{
    static const std::vector<ParamAttr> attrs = {
        OCC_MUSCLE_FIELD(max_isometric_force),
        OCC_MUSCLE_FIELD(optimal_fiber_length),
        OCC_MUSCLE_FIELD(tendon_slack_length),
        {"pennation_angle", offsetof(occ_muscle_params, pennation_angle_at_optimal)},
        OCC_MUSCLE_FIELD(max_contraction_velocity),
        OCC_MUSCLE_FIELD(fiber_damping),
        OCC_MUSCLE_FIELD(activation_time_constant),
        OCC_MUSCLE_FIELD(deactivation_time_constant),
        OCC_MUSCLE_FIELD(minimum_activation),
    };
    return attrs;
}
const size_t kRequiredMuscleAttrs = 4;

/* The curve elements inside <occ:muscle>, at most one each, every attribute optional. */
struct CurveElement {
    const char *tag;
    std::vector<ParamAttr> attrs;
};

const std::vector<CurveElement> &curve_elements()
{
    static const std::vector<CurveElement> elements = {
        {"occ:active_force_length",
         {AFL(min_norm_active_fiber_length), AFL(transition_norm_fiber_length),
          AFL(max_norm_active_fiber_length), AFL(shallow_ascending_slope), AFL(minimum_value)}},
        {"occ:force_velocity",
         {FV(concentric_slope_at_vmax), FV(concentric_slope_near_vmax), FV(isometric_slope),
          FV(eccentric_slope_at_vmax), FV(eccentric_slope_near_vmax),
          FV(max_eccentric_velocity_force_multiplier), FV(concentric_curviness),
          FV(eccentric_curviness)}},
        {"occ:fiber_force_length",
         {FPE(strain_at_zero_force), FPE(strain_at_one_norm_force), FPE(stiffness_at_low_force),
          FPE(stiffness_at_one_norm_force), FPE(curviness)}},
        {"occ:tendon_force_length",
         {TFL(strain_at_one_norm_force), TFL(stiffness_at_one_norm_force),
          TFL(norm_force_at_toe_end), TFL(curviness)}},
    };
    return elements;
}

#undef OCC_MUSCLE_FIELD
#undef OCC_CURVE_FIELD
#undef AFL
#undef FV
#undef FPE
#undef TFL

std::vector<std::string> names_of(const std::vector<ParamAttr> &attrs)
{
    std::vector<std::string> out;
    for (const ParamAttr &a : attrs) out.push_back(a.name);
    return out;
}

/* ---- occ: element shapes: where each may appear and which attributes it takes ---- */

struct OccShape {
    const char *tag;
    const char *parent;
    std::vector<std::string> attrs;
};

std::vector<OccShape> make_occ_shapes()
{
    std::vector<std::string> muscle = names_of(muscle_attrs());
    muscle.insert(muscle.begin(), "name");
    muscle.push_back("tendon");
    std::vector<OccShape> shapes = {
        {"occ:point", "robot", {"name", "link", "xyz"}},
        {"occ:spherical", "joint", {"order"}},
        {"occ:bushing", "joint", {}},
        {"occ:passive", "joint",
         {"axis", "stiffness", "damping", "neutral", "lower", "upper", "stiffening"}},
        {"occ:curve", "occ:passive", {"symmetry", "points"}},
        {"occ:capsule", "collision", {}},
        {"occ:muscle", "robot", muscle},
        {"occ:via", "occ:muscle", {"link", "xyz"}},
    };
    for (const CurveElement &c : curve_elements())
        shapes.push_back({c.tag, "occ:muscle", names_of(c.attrs)});
    return shapes;
}

const std::vector<OccShape> &occ_shapes()
{
    static const std::vector<OccShape> shapes = make_occ_shapes();
    return shapes;
}

const OccShape *find_shape(const std::string &tag)
{
    for (const OccShape &s : occ_shapes())
        if (tag == s.tag) return &s;
    return nullptr;
}

bool is_occ(const char *name) { return std::strncmp(name, "occ:", 4) == 0; }

/* ---- urdfdom's console output, captured instead of printed ---- */

/* One process-wide handler: console_bridge remembers the handler it replaces, so a handler
 * object that died with the call could be brought back by restorePreviousOutputHandler(). */
class CaptureHandler : public console_bridge::OutputHandler {
public:
    std::string *sink = nullptr;
    void log(const std::string &text, console_bridge::LogLevel level, const char *, int) override
    {
        if (!sink || level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
        if (!sink->empty()) *sink += "; ";
        *sink += text;
    }
};

CaptureHandler &capture_handler()
{
    static CaptureHandler handler;
    return handler;
}

/* Installs the capture handler for its lifetime and puts the caller's handler back after. */
class ConsoleCapture {
public:
    explicit ConsoleCapture(std::string *sink) : previous_(console_bridge::getOutputHandler())
    {
        capture_handler().sink = sink;
        console_bridge::useOutputHandler(&capture_handler());
    }
    ~ConsoleCapture()
    {
        console_bridge::useOutputHandler(previous_);
        capture_handler().sink = nullptr;
    }
    ConsoleCapture(const ConsoleCapture &) = delete;
    ConsoleCapture &operator=(const ConsoleCapture &) = delete;

private:
    console_bridge::OutputHandler *previous_;
};

/* ---- the reader ---- */

class Reader {
public:
    explicit Reader(const std::string &file) : file_(file), folder_(folder_of(file)) {}

    bool run(occ_model_desc **out);
    const std::string &error() const { return err_; }

private:
    std::string file_, folder_, text_, robot_name_, err_;
    int robot_line_ = 1;
    bool ns_declared_ = false;
    std::vector<LinkX> links_;
    std::vector<JointX> joints_;
    std::vector<PointX> points_;
    std::vector<MuscleX> muscles_;
    std::map<std::string, int> link_index_, joint_index_, point_index_, muscle_index_;
    /* the last muscle that passed check_muscle_params, compiled: the next one copies the
     * curves they share instead of fitting them again (occ_muscle_init_like) */
    std::unique_ptr<occ_muscle> checked_, checking_{new occ_muscle()};

    bool fail(int line, const std::string &owner, const std::string &rule);
    bool fail_at(const TiXmlElement *el, const std::string &rule)
    {
        return fail(el->Row(), owner_of(el), rule);
    }
    std::string owner_of(const TiXmlElement *el) const;

    bool read_text();
    bool parse_xml(TiXmlDocument *doc);
    bool check_robot(const TiXmlElement *robot);
    bool check_occ_tree(const TiXmlElement *el);
    bool check_occ_element(const TiXmlElement *el);
    bool check_attributes(const TiXmlElement *el);

    bool numbers(const TiXmlElement *el, const char *attr, size_t n, double *out, bool required,
                 bool *present = nullptr);
    bool non_negative(const TiXmlElement *el, const char *attr, double v);
    bool name_of(const TiXmlElement *el, std::string *name);
    const TiXmlElement *only_child(const TiXmlElement *el, const char *tag, bool required);

    bool read_links(const TiXmlElement *robot);
    bool read_link(const TiXmlElement *el);
    bool check_inertial(const TiXmlElement *link);
    bool check_inertia_tensor(const TiXmlElement *inertia, const double I[6]);
    bool check_origin(const TiXmlElement *parent);
    bool read_collision(const TiXmlElement *el, GeomX *g);
    bool read_shape(const TiXmlElement *shape, GeomX *g);
    bool load_mesh(const TiXmlElement *mesh, const std::string &path, const double scale[3],
                   GeomX *g);

    bool read_joints(const TiXmlElement *robot);
    bool read_joint(const TiXmlElement *el, int index);
    bool check_joint_links(const TiXmlElement *el, JointX *j, int index);
    bool check_axis_and_limit(const TiXmlElement *el, const JointX &j);
    bool read_extension(const TiXmlElement *el, JointX *j);
    bool read_passives(const TiXmlElement *el, JointX *j);
    bool read_passive(const TiXmlElement *el, const JointX &j, PassiveX *p);
    bool passive_axis(const TiXmlElement *el, const JointX &j, int *axis);
    bool read_curve(const TiXmlElement *el, PassiveX *p);

    bool check_tree();
    bool read_points(const TiXmlElement *robot);
    bool read_point(const TiXmlElement *el);

    bool read_muscles(const TiXmlElement *robot);
    bool read_muscle(const TiXmlElement *el);
    bool check_muscle_name(const TiXmlElement *el, const std::string &name);
    bool read_params(const TiXmlElement *el, const std::vector<ParamAttr> &attrs,
                     size_t n_required, occ_muscle_params *p);
    bool read_tendon(const TiXmlElement *el, occ_muscle_params *p);
    bool read_vias(const TiXmlElement *el, MuscleX *m);
    bool read_via(const TiXmlElement *el, occ_via_desc *v);
    bool check_muscle_params(const TiXmlElement *el, const occ_muscle_params &p);

    bool parse_with_urdfdom(urdf::ModelInterfaceSharedPtr *model);
    bool fill(const urdf::ModelInterface &model, occ_model_desc *d);
    bool fill_link(const urdf::ModelInterface &model, const LinkX &x, occ_link_desc *l);
    bool fill_geom(const urdf::Collision &c, const GeomX &x, occ_geom_desc *g);
    bool fill_joint(const urdf::ModelInterface &model, const JointX &x, occ_joint_desc *j);
    void fill_muscles(occ_model_desc *d);
};

bool Reader::fail(int line, const std::string &owner, const std::string &rule)
{
    if (line < 1) line = 1;
    err_ = file_ + ":" + std::to_string(line) + ": " + (owner.empty() ? "" : owner + ": ") + rule;
    return false;
}

/* "link 'C4'", "joint 'C4-C5'", "occ:passive axis 'z' of joint 'C4-C5'", "occ:point 'head_cg'",
 * "occ:muscle 'stern_mast_R'" or "robot 'name'": the nearest element a user would look for,
 * from el upwards. */
std::string Reader::owner_of(const TiXmlElement *el) const
{
    for (const TiXmlNode *n = el; n; n = n->Parent()) {
        const TiXmlElement *e = n->ToElement();
        if (!e) continue;
        std::string tag = e->Value();
        const char *name = e->Attribute("name");
        if (tag == "occ:passive") {
            const char *axis = e->Attribute("axis");
            std::string s = axis ? "occ:passive axis " + quoted(axis) : "occ:passive";
            const TiXmlElement *up = e->Parent() ? e->Parent()->ToElement() : nullptr;
            return up ? s + " of " + owner_of(up) : s;
        }
        if (tag == "link" || tag == "joint" || tag == "occ:point" || tag == "occ:muscle")
            return name && *name ? tag + " " + quoted(name) : tag;
        if (tag == "robot" && !e->Parent()->ToElement())
            return robot_name_.empty() ? "robot" : "robot " + quoted(robot_name_);
    }
    return "";
}

/* ---- step 1 and 2: the file and its XML ---- */

bool Reader::read_text()
{
    if (file_.size() >= OCC_PATH_MAX) {
        err_ = file_ + ": the path is longer than " + std::to_string(OCC_PATH_MAX - 1) + " bytes";
        return false;
    }
    errno = 0;
    FILE *f = std::fopen(file_.c_str(), "rb");
    if (!f) {
        err_ = file_ + ": cannot read the file: " + std::strerror(errno);
        return false;
    }
    char buf[65536];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text_.append(buf, n);
    int read_errno = errno; /* a directory opens but fails to read, with EISDIR */
    bool bad = std::ferror(f) != 0;
    std::fclose(f);
    if (bad) {
        err_ = file_ + ": cannot read the file: " + std::strerror(read_errno ? read_errno : EIO);
        return false;
    }
    /* TinyXML stops at a NUL byte and would silently read half a file */
    if (text_.find('\0') != std::string::npos) {
        err_ = file_ + ": not a text file (it contains a NUL byte)";
        return false;
    }
    return true;
}

bool Reader::parse_xml(TiXmlDocument *doc)
{
    doc->Parse(text_.c_str());
    if (doc->Error()) {
        err_ = file_ + ":" + std::to_string(doc->ErrorRow() > 0 ? doc->ErrorRow() : 1) + ":" +
               std::to_string(doc->ErrorCol() > 0 ? doc->ErrorCol() : 1) +
               ": malformed XML: " + doc->ErrorDesc();
        return false;
    }
    const TiXmlElement *root = doc->RootElement();
    if (!root) return fail(1, "", "no <robot> element");
    if (std::string(root->Value()) != "robot")
        return fail(root->Row(), "", "the top element is " + tag_of(root) + ", expected <robot>");
    if (const TiXmlElement *other = root->NextSiblingElement())
        return fail(other->Row(), "", "a second top element " + tag_of(other) +
                                          " after <robot> (only one is allowed)");
    return true;
}

/* ---- attribute helpers ---- */

/* Reads attribute attr of el as exactly n finite numbers. A missing attribute is an error
 * only when required; present (if given) tells whether it was there. */
bool Reader::numbers(const TiXmlElement *el, const char *attr, size_t n, double *out,
                     bool required, bool *present)
{
    const char *v = el->Attribute(attr);
    if (present) *present = v != nullptr;
    if (!v) return required ? fail_at(el, tag_of(el) + " needs attribute " + quoted(attr)) : true;
    std::vector<std::string> toks = split_ws(v);
    bool ok = toks.size() == n;
    for (size_t i = 0; ok && i < n; ++i) ok = parse_finite(toks[i], &out[i]);
    if (ok) return true;
    if (n == 1)
        return fail_at(el, tag_of(el) + " attribute " + quoted(attr) +
                               " is not a finite number: " + shown(v));
    return fail_at(el, tag_of(el) + " attribute " + quoted(attr) + " needs " +
                           std::to_string(n) + " finite numbers: " + shown(v));
}

bool Reader::non_negative(const TiXmlElement *el, const char *attr, double v)
{
    if (v >= 0) return true;
    return fail_at(el, tag_of(el) + " attribute " + quoted(attr) + " must be >= 0 (got " +
                           fmt_num(v) + ")");
}

/* The name attribute of a link, joint or occ:point: present, non-empty, fits the desc. */
bool Reader::name_of(const TiXmlElement *el, std::string *name)
{
    const char *v = el->Attribute("name");
    if (!v || !*v) return fail_at(el, tag_of(el) + " needs a non-empty attribute 'name'");
    if (std::strlen(v) >= OCC_NAME_MAX)
        return fail_at(el, "name is longer than " + std::to_string(OCC_NAME_MAX - 1) + " bytes");
    *name = v;
    return true;
}

/* The single child <tag> of el, or nullptr. A missing required child and a repeated child
 * are errors: they set err_, which callers of an optional child test after the call. */
const TiXmlElement *Reader::only_child(const TiXmlElement *el, const char *tag, bool required)
{
    const TiXmlElement *c = el->FirstChildElement(tag);
    if (!c) {
        if (required) fail_at(el, tag_of(el) + " has no <" + std::string(tag) + ">");
        return nullptr;
    }
    if (const TiXmlElement *again = c->NextSiblingElement(tag)) {
        fail(again->Row(), owner_of(el),
             tag_of(el) + " has more than one <" + std::string(tag) + ">");
        return nullptr;
    }
    return c;
}

/* ---- step 3a: the robot and the placement of every occ: element ---- */

bool Reader::check_robot(const TiXmlElement *robot)
{
    robot_line_ = robot->Row();
    if (!name_of(robot, &robot_name_)) return false;
    const char *ns = robot->Attribute("xmlns:occ");
    if (ns && std::string(ns) != kOccNamespace)
        return fail_at(robot, "xmlns:occ is " + shown(ns) + ", expected " + quoted(kOccNamespace));
    ns_declared_ = ns != nullptr;
    return check_occ_tree(robot);
}

/* Every occ: element anywhere in the document must be a known one, in its place, with known
 * attributes; occ:-prefixed attributes are not part of the format at all. */
bool Reader::check_occ_tree(const TiXmlElement *el)
{
    if (!check_attributes(el)) return false;
    if (is_occ(el->Value()) && !check_occ_element(el)) return false;
    for (const TiXmlElement *c = el->FirstChildElement(); c; c = c->NextSiblingElement())
        if (!check_occ_tree(c)) return false;
    return true;
}

bool Reader::check_attributes(const TiXmlElement *el)
{
    const OccShape *shape = is_occ(el->Value()) ? find_shape(el->Value()) : nullptr;
    for (const TiXmlAttribute *a = el->FirstAttribute(); a; a = a->Next()) {
        std::string name = a->Name();
        bool known = true;
        if (shape) {
            known = false;
            for (const std::string &ok : shape->attrs) known = known || name == ok;
        } else if (is_occ(name.c_str())) {
            known = false;
        }
        if (!known)
            return fail_at(el, "unknown attribute " + quoted(name) + " on " + tag_of(el));
    }
    return true;
}

bool Reader::check_occ_element(const TiXmlElement *el)
{
    const OccShape *shape = find_shape(el->Value());
    if (!shape) return fail_at(el, "unknown element " + tag_of(el));
    if (!ns_declared_)
        return fail_at(el, tag_of(el) + " is used but <robot> does not declare xmlns:occ=\"" +
                               std::string(kOccNamespace) + "\"");
    const TiXmlElement *parent = el->Parent()->ToElement();
    if (!parent || std::string(parent->Value()) != shape->parent)
        return fail_at(el, tag_of(el) + " is not allowed inside " +
                               (parent ? tag_of(parent) : std::string("the document")) +
                               " (it belongs in <" + shape->parent + ">)");
    /* extension elements hold nothing but their own occ: children, checked on the way down */
    for (const TiXmlElement *c = el->FirstChildElement(); c; c = c->NextSiblingElement())
        if (!is_occ(c->Value()))
            return fail(c->Row(), owner_of(el), "unexpected element " + tag_of(c) + " inside " + tag_of(el));
    return true;
}

/* ---- step 3b: links ---- */

bool Reader::read_links(const TiXmlElement *robot)
{
    for (const TiXmlElement *el = robot->FirstChildElement("link"); el;
         el = el->NextSiblingElement("link"))
        if (!read_link(el)) return false;
    if (links_.empty()) return fail(robot_line_, owner_of(robot), "the robot has no <link>");
    return true;
}

bool Reader::read_link(const TiXmlElement *el)
{
    LinkX link;
    link.line = el->Row();
    if (!name_of(el, &link.name)) return false;
    auto seen = link_index_.find(link.name);
    if (seen != link_index_.end())
        return fail_at(el, "duplicate link name (first defined at line " +
                               std::to_string(links_[seen->second].line) + ")");
    if (!check_inertial(el)) return false;
    for (const TiXmlElement *c = el->FirstChildElement("collision"); c;
         c = c->NextSiblingElement("collision")) {
        GeomX g;
        if (!read_collision(c, &g)) return false;
        if (g.name.empty()) g.name = link.name + "#" + std::to_string(link.geoms.size());
        if (g.name.size() >= OCC_NAME_MAX)
            return fail_at(c, "collision name " + quoted(g.name) + " is longer than " +
                                  std::to_string(OCC_NAME_MAX - 1) + " characters");
        for (const GeomX &other : link.geoms)
            if (other.name == g.name)
                return fail_at(c, "collision name " + quoted(g.name) + " is used twice in link " +
                                      quoted(link.name));
        link.geoms.push_back(std::move(g));
    }
    link_index_[link.name] = (int)links_.size();
    links_.push_back(std::move(link));
    return true;
}

/* The optional <origin xyz rpy> child of parent: 3 finite numbers each. */
bool Reader::check_origin(const TiXmlElement *parent)
{
    const TiXmlElement *o = only_child(parent, "origin", false);
    if (!o) return err_.empty();
    double v[3];
    return numbers(o, "xyz", 3, v, false) && numbers(o, "rpy", 3, v, false);
}

bool Reader::check_inertial(const TiXmlElement *link)
{
    const TiXmlElement *in = link->FirstChildElement("inertial");
    if (!in) return fail_at(link, "no <inertial> (every link needs a mass and an inertia)");
    if (!only_child(link, "inertial", true)) return false;
    if (!check_origin(in)) return false;
    const TiXmlElement *mass = only_child(in, "mass", true);
    if (!mass) return false;
    double m;
    if (!numbers(mass, "value", 1, &m, true)) return false;
    if (!(m > 0)) return fail_at(mass, "<mass> value must be > 0 (got " + fmt_num(m) + ")");
    const TiXmlElement *inertia = only_child(in, "inertia", true);
    if (!inertia) return false;
    static const char *const names[6] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
    double I[6];
    for (int i = 0; i < 6; ++i)
        if (!numbers(inertia, names[i], 1, &I[i], true)) return false;
    return check_inertia_tensor(inertia, I);
}

/* A physical inertia: positive definite, and its principal moments satisfy the triangle
 * inequality (no moment exceeds the sum of the other two; equality is a flat body). */
bool Reader::check_inertia_tensor(const TiXmlElement *inertia, const double I[6])
{
    double ev[3];
    sym3_eigenvalues(I, ev);
    std::string list = fmt_num(ev[0]) + ", " + fmt_num(ev[1]) + ", " + fmt_num(ev[2]);
    if (!(ev[0] > 0))
        return fail_at(inertia, "inertia is not positive definite (eigenvalues " + list + ")");
    /* relative slack so that an exactly flat body (a thin disc) passes despite rounding */
    if (ev[0] + ev[1] < ev[2] - 1e-9 * (ev[0] + ev[1] + ev[2]))
        return fail_at(inertia, "inertia violates the triangle inequality (principal moments " +
                                    list + ": " + fmt_num(ev[0]) + " + " + fmt_num(ev[1]) +
                                    " < " + fmt_num(ev[2]) + ")");
    return true;
}

bool Reader::read_collision(const TiXmlElement *el, GeomX *g)
{
    g->line = el->Row();
    if (const char *name = el->Attribute("name")) g->name = name;
    if (!check_origin(el)) return false;
    const TiXmlElement *geom = only_child(el, "geometry", true);
    if (!geom) return false;
    const TiXmlElement *shape = geom->FirstChildElement();
    if (!shape) return fail_at(geom, "<geometry> has no shape");
    if (const TiXmlElement *more = shape->NextSiblingElement())
        return fail(more->Row(), owner_of(geom), "<geometry> has more than one shape");
    if (!read_shape(shape, g)) return false;
    const TiXmlElement *capsule = only_child(el, "occ:capsule", false);
    if (!err_.empty()) return false;
    if (capsule && std::string(shape->Value()) != "cylinder")
        return fail_at(capsule, "<occ:capsule> needs a <cylinder> geometry, not " + tag_of(shape));
    g->capsule = capsule != nullptr;
    return true;
}

bool Reader::read_shape(const TiXmlElement *shape, GeomX *g)
{
    std::string kind = shape->Value();
    double v[3];
    if (kind == "box") {
        if (!numbers(shape, "size", 3, v, true)) return false;
        if (!(v[0] > 0 && v[1] > 0 && v[2] > 0))
            return fail_at(shape, "<box> size must be > 0 (got " + shown(shape->Attribute("size")) + ")");
    } else if (kind == "sphere" || kind == "cylinder") {
        if (!numbers(shape, "radius", 1, &v[0], true)) return false;
        if (!(v[0] > 0)) return fail_at(shape, tag_of(shape) + " radius must be > 0 (got " + fmt_num(v[0]) + ")");
        if (kind == "cylinder") {
            if (!numbers(shape, "length", 1, &v[1], true)) return false;
            if (!(v[1] > 0)) return fail_at(shape, "<cylinder> length must be > 0 (got " + fmt_num(v[1]) + ")");
        }
    } else if (kind == "mesh") {
        const char *file = shape->Attribute("filename");
        if (!file || !*file) return fail_at(shape, "<mesh> needs attribute 'filename'");
        if (std::strstr(file, "://"))
            return fail_at(shape, "<mesh> filename " + shown(file) +
                                      " is a URI; give a path relative to the URDF file");
        double scale[3] = {1, 1, 1};
        if (!numbers(shape, "scale", 3, scale, false)) return false;
        if (!(scale[0] > 0 && scale[1] > 0 && scale[2] > 0))
            return fail_at(shape, "<mesh> scale must be > 0 (got " + shown(shape->Attribute("scale")) + ")");
        std::string path = file[0] == '/' ? std::string(file) : folder_ + file;
        return load_mesh(shape, path, scale, g);
    } else {
        return fail_at(shape, "unknown geometry " + tag_of(shape) +
                                  " (box, sphere, cylinder or mesh)");
    }
    return true;
}

/* Flattens every mesh of an assimp scene into one triangle list in the geometry frame: each
 * mesh is placed by the product of its node transforms, then scaled by the URDF scale. */
void flatten_node(const aiScene *scene, const aiNode *node, const aiMatrix4x4 &parent,
                  const double scale[3], GeomX *g)
{
    aiMatrix4x4 global = parent * node->mTransformation;
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
        const aiMesh *mesh = scene->mMeshes[node->mMeshes[k]];
        int base = (int)(g->vertices.size() / 3);
        for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
            aiVector3D v = global * mesh->mVertices[i];
            g->vertices.push_back(v.x * scale[0]);
            g->vertices.push_back(v.y * scale[1]);
            g->vertices.push_back(v.z * scale[2]);
        }
        /* after aiProcess_Triangulate, faces with fewer indices are points and lines */
        for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
            const aiFace &face = mesh->mFaces[f];
            if (face.mNumIndices != 3) continue;
            for (int i = 0; i < 3; ++i) g->triangles.push_back(base + (int)face.mIndices[i]);
        }
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c)
        flatten_node(scene, node->mChildren[c], global, scale, g);
}

/* Counts what a scene would flatten to, so that the int fields of the desc cannot overflow. */
void count_node(const aiScene *scene, const aiNode *node, double *vertices, double *faces)
{
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
        *vertices += scene->mMeshes[node->mMeshes[k]]->mNumVertices;
        *faces += scene->mMeshes[node->mMeshes[k]]->mNumFaces;
    }
    for (unsigned c = 0; c < node->mNumChildren; ++c)
        count_node(scene, node->mChildren[c], vertices, faces);
}

bool Reader::load_mesh(const TiXmlElement *mesh, const std::string &path, const double scale[3],
                       GeomX *g)
{
    g->mesh = true;
    g->mesh_path = path;
    if (path.size() >= OCC_PATH_MAX)
        return fail_at(mesh, "mesh path is longer than " + std::to_string(OCC_PATH_MAX - 1) + " bytes");
    struct stat st;
    if (stat(path.c_str(), &st) != 0)
        return fail_at(mesh, "mesh file " + quoted(path) +
                                 (errno == ENOENT ? std::string(" does not exist")
                                                  : ": " + std::string(std::strerror(errno))));
    if (!S_ISREG(st.st_mode)) return fail_at(mesh, "mesh file " + quoted(path) + " is not a regular file");
    /* DropNormals lets JoinIdenticalVertices merge corners that differ only by face normal (STL) */
    const aiScene *scene = aiImportFile(path.c_str(), aiProcess_Triangulate |
                                                          aiProcess_JoinIdenticalVertices |
                                                          aiProcess_DropNormals);
    if (!scene) return fail_at(mesh, "mesh file " + quoted(path) + " cannot be read: " + aiGetErrorString());
    std::unique_ptr<const aiScene, void (*)(const aiScene *)> guard(scene, aiReleaseImport);
    if (!scene->mRootNode) return fail_at(mesh, "mesh file " + quoted(path) + " has no triangles");
    double nv = 0, nf = 0;
    count_node(scene, scene->mRootNode, &nv, &nf);
    if (3 * nv > INT_MAX || 3 * nf > INT_MAX)
        return fail_at(mesh, "mesh file " + quoted(path) + " is too large");
    flatten_node(scene, scene->mRootNode, aiMatrix4x4(), scale, g);
    if (g->triangles.empty()) return fail_at(mesh, "mesh file " + quoted(path) + " has no triangles");
    for (double x : g->vertices)
        if (!std::isfinite(x))
            return fail_at(mesh, "mesh file " + quoted(path) + " has a vertex that is not finite");
    return true;
}

/* ---- step 3c: joints ---- */

bool Reader::read_joints(const TiXmlElement *robot)
{
    for (const TiXmlElement *el = robot->FirstChildElement("joint"); el;
         el = el->NextSiblingElement("joint"))
        if (!read_joint(el, (int)joints_.size())) return false;
    return true;
}

bool Reader::read_joint(const TiXmlElement *el, int index)
{
    JointX j;
    j.line = el->Row();
    if (!name_of(el, &j.name)) return false;
    auto seen = joint_index_.find(j.name);
    if (seen != joint_index_.end())
        return fail_at(el, "duplicate joint name (first defined at line " +
                               std::to_string(joints_[seen->second].line) + ")");
    const char *type = el->Attribute("type");
    if (!type) return fail_at(el, "<joint> needs attribute 'type'");
    j.type = type;
    if (j.type != "fixed" && j.type != "revolute" && j.type != "continuous" &&
        j.type != "prismatic" && j.type != "floating")
        return fail_at(el, "joint type " + quoted(j.type) +
                               " is not supported (fixed, revolute, continuous, prismatic or floating)");
    if (!check_joint_links(el, &j, index) || !check_origin(el) || !check_axis_and_limit(el, j) ||
        !read_extension(el, &j) || !read_passives(el, &j))
        return false;
    joint_index_[j.name] = index;
    joints_.push_back(std::move(j));
    return true;
}

/* <parent link> and <child link> name existing, different links; a link has one parent. */
bool Reader::check_joint_links(const TiXmlElement *el, JointX *j, int index)
{
    const TiXmlElement *p = only_child(el, "parent", true);
    if (!p) return false;
    const TiXmlElement *c = only_child(el, "child", true);
    if (!c) return false;
    const char *pl = p->Attribute("link"), *cl = c->Attribute("link");
    if (!pl) return fail_at(p, "<parent> needs attribute 'link'");
    if (!cl) return fail_at(c, "<child> needs attribute 'link'");
    j->parent = pl, j->child = cl;
    auto pi = link_index_.find(j->parent), ci = link_index_.find(j->child);
    if (pi == link_index_.end()) return fail_at(p, "parent link " + quoted(j->parent) + " does not exist");
    if (ci == link_index_.end()) return fail_at(c, "child link " + quoted(j->child) + " does not exist");
    if (pi->second == ci->second) return fail_at(c, "link " + quoted(j->child) + " cannot be its own parent");
    LinkX &child = links_[ci->second];
    if (child.parent_joint >= 0)
        return fail_at(c, "link " + quoted(j->child) + " already has a parent (joint " +
                              quoted(joints_[child.parent_joint].name) + " at line " +
                              std::to_string(joints_[child.parent_joint].line) +
                              "): a link has at most one parent, no loops");
    j->parent_link = pi->second, j->child_link = ci->second;
    child.parent_joint = index;
    return true;
}

bool Reader::check_axis_and_limit(const TiXmlElement *el, const JointX &j)
{
    bool one_dof = j.type == "revolute" || j.type == "continuous" || j.type == "prismatic";
    /* URDF tools ignore <axis> and <limit> on fixed and floating joints, and so does occusim */
    if (!one_dof) return true;
    const TiXmlElement *axis = only_child(el, "axis", false);
    if (!err_.empty()) return false;
    if (axis) {
        double a[3];
        if (!numbers(axis, "xyz", 3, a, true)) return false;
        if (!(std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) > 1e-12))
            return fail_at(axis, "<axis> xyz must not be zero (got " + shown(axis->Attribute("xyz")) + ")");
    }
    const TiXmlElement *limit = only_child(el, "limit", false);
    if (!err_.empty()) return false;
    if (!limit && j.type == "continuous") return true;
    if (!limit)
        return fail_at(el, "a " + j.type + " joint needs a <limit> (lower upper effort velocity)");
    double lower = 0, upper = 0, v;
    if (!numbers(limit, "lower", 1, &lower, false) || !numbers(limit, "upper", 1, &upper, false) ||
        !numbers(limit, "effort", 1, &v, true) || !numbers(limit, "velocity", 1, &v, true))
        return false;
    if (j.type != "continuous" && lower > upper)
        return fail_at(limit, "<limit> lower (" + fmt_num(lower) + ") must be <= upper (" +
                                  fmt_num(upper) + ")");
    return true;
}

bool Reader::read_extension(const TiXmlElement *el, JointX *j)
{
    const TiXmlElement *sph = only_child(el, "occ:spherical", false);
    if (!err_.empty()) return false;
    const TiXmlElement *bush = only_child(el, "occ:bushing", false);
    if (!err_.empty()) return false;
    if (sph && bush)
        return fail_at(bush, "a joint has either <occ:spherical> or <occ:bushing>, not both");
    const TiXmlElement *ext = sph ? sph : bush;
    if (!ext) return true;
    if (j->type != "floating")
        return fail_at(ext, tag_of(ext) + " needs a floating joint, not " + quoted(j->type));
    j->ext = sph ? Ext::Spherical : Ext::Bushing;
    j->order = "zxy";
    const char *order = sph ? sph->Attribute("order") : nullptr;
    if (!order) return true;
    std::string o = order;
    bool perm = o.size() == 3 && o.find('x') != std::string::npos &&
                o.find('y') != std::string::npos && o.find('z') != std::string::npos;
    if (!perm)
        return fail_at(sph, "<occ:spherical> order " + shown(order) +
                                " is not a permutation of x, y, z (e.g. 'zxy')");
    j->order = o;
    return true;
}

bool Reader::read_passives(const TiXmlElement *el, JointX *j)
{
    for (const TiXmlElement *p = el->FirstChildElement("occ:passive"); p;
         p = p->NextSiblingElement("occ:passive")) {
        PassiveX px;
        if (!read_passive(p, *j, &px)) return false;
        for (const PassiveX &other : j->passive)
            if (other.d.axis == px.d.axis)
                return fail_at(p, "a second <occ:passive> for the same axis (first at line " +
                                      std::to_string(other.d.line) + ")");
        j->passive.push_back(std::move(px));
    }
    return true;
}

/* The coordinate a passive law acts on: the joint's only one, or axis= on 3/6-DOF joints. */
bool Reader::passive_axis(const TiXmlElement *el, const JointX &j, int *axis)
{
    const char *a = el->Attribute("axis");
    if (j.type == "fixed") return fail_at(el, "<occ:passive> on a fixed joint (it has no coordinate)");
    if (j.type != "floating") {
        if (a) return fail_at(el, "<occ:passive> takes no 'axis' on a " + j.type + " joint (it has one coordinate)");
        *axis = OCC_AXIS_SINGLE;
        return true;
    }
    if (j.ext == Ext::None)
        return fail_at(el, "<occ:passive> on a floating joint needs <occ:spherical> or <occ:bushing>");
    if (!a) return fail_at(el, "<occ:passive> needs attribute 'axis' on a 3- or 6-DOF joint");
    static const char *const names[6] = {"x", "y", "z", "tx", "ty", "tz"};
    for (int i = 0; i < 6; ++i) {
        if (std::strcmp(a, names[i]) != 0) continue;
        if (i >= OCC_AXIS_TX && j.ext != Ext::Bushing)
            return fail_at(el, "<occ:passive> axis " + quoted(a) + " is a translation: only on <occ:bushing> joints");
        *axis = i;
        return true;
    }
    return fail_at(el, "<occ:passive> axis " + shown(a) + " is not one of x, y, z, tx, ty, tz");
}

bool Reader::read_passive(const TiXmlElement *el, const JointX &j, PassiveX *p)
{
    occ_passive_desc &d = p->d;
    d.line = el->Row();
    if (!passive_axis(el, j, &d.axis)) return false;
    bool has_k, has_lower, has_upper, has_s;
    if (!numbers(el, "stiffness", 1, &d.stiffness, false, &has_k) ||
        !numbers(el, "damping", 1, &d.damping, false) ||
        !numbers(el, "neutral", 1, &d.neutral, false) ||
        !numbers(el, "lower", 1, &d.range_lower, false, &has_lower) ||
        !numbers(el, "upper", 1, &d.range_upper, false, &has_upper) ||
        !numbers(el, "stiffening", 1, &d.range_stiffening, false, &has_s))
        return false;
    /* a negative stiffness would push the joint away from neutral, like a falling curve */
    if (!non_negative(el, "stiffness", d.stiffness) || !non_negative(el, "damping", d.damping) ||
        !non_negative(el, "stiffening", d.range_stiffening))
        return false;
    if (has_lower != has_upper)
        return fail_at(el, std::string("<occ:passive> has '") + (has_lower ? "lower" : "upper") +
                               "' without '" + (has_lower ? "upper" : "lower") + "'");
    if (has_lower && !(d.range_lower < d.range_upper))
        return fail_at(el, "<occ:passive> lower (" + fmt_num(d.range_lower) + ") must be < upper (" +
                               fmt_num(d.range_upper) + ")");
    if (has_s && !has_lower)
        return fail_at(el, "<occ:passive> 'stiffening' needs 'lower' and 'upper' (the range it acts beyond)");
    d.has_range = has_lower;
    const TiXmlElement *curve = only_child(el, "occ:curve", false);
    if (!err_.empty()) return false;
    if (!curve) return true;
    if (has_k) return fail_at(curve, "give either 'stiffness' or <occ:curve>, not both");
    return read_curve(curve, p);
}

bool Reader::read_curve(const TiXmlElement *el, PassiveX *p)
{
    const char *sym = el->Attribute("symmetry");
    if (!sym) return fail_at(el, "<occ:curve> needs attribute 'symmetry' (odd or two-sided)");
    if (std::string(sym) == "odd") p->d.curve = OCC_CURVE_ODD;
    else if (std::string(sym) == "two-sided") p->d.curve = OCC_CURVE_TWO_SIDED;
    else return fail_at(el, "<occ:curve> symmetry " + shown(sym) + " is not 'odd' or 'two-sided'");
    const char *pts = el->Attribute("points");
    if (!pts) return fail_at(el, "<occ:curve> needs attribute 'points'");
    std::vector<std::string> toks = split_ws(pts);
    std::vector<double> &v = p->points;
    v.resize(toks.size());
    for (size_t i = 0; i < toks.size(); ++i)
        if (!parse_finite(toks[i], &v[i]))
            return fail_at(el, "<occ:curve> points: " + shown(toks[i].c_str()) + " is not a finite number");
    if (v.size() % 2)
        return fail_at(el, "<occ:curve> points come in pairs (deflection moment), got " +
                               std::to_string(v.size()) + " numbers");
    size_t n = v.size() / 2;
    if (n < 2) return fail_at(el, "<occ:curve> needs at least 2 points, got " + std::to_string(n));
    if (p->d.curve == OCC_CURVE_ODD && !(v[0] == 0 && v[1] == 0))
        return fail_at(el, "an odd <occ:curve> starts at 0 0 (got " + fmt_num(v[0]) + " " + fmt_num(v[1]) + ")");
    for (size_t i = 1; i < n; ++i) {
        std::string at = "point " + std::to_string(i + 1) + ": ";
        if (!(v[2 * i] > v[2 * i - 2]))
            return fail_at(el, "<occ:curve> deflections must increase strictly (" + at +
                                   fmt_num(v[2 * i]) + " after " + fmt_num(v[2 * i - 2]) + ")");
        if (v[2 * i + 1] < v[2 * i - 1])
            return fail_at(el, "<occ:curve> moments must not decrease (" + at +
                                   fmt_num(v[2 * i + 1]) + " after " + fmt_num(v[2 * i - 1]) + ")");
    }
    p->d.n_points = (int)n;
    return true;
}

/* ---- step 3d: the tree and the points ---- */

/* Every link has at most one parent already; follow parents from each link: a walk that
 * meets a link of its own path is a loop; with no loop, exactly one link may be parentless. */
bool Reader::check_tree()
{
    std::vector<int> state(links_.size(), 0); /* 0 unseen, 1 on the current path, 2 done */
    for (size_t start = 0; start < links_.size(); ++start) {
        std::vector<int> path;
        int k = (int)start;
        while (k >= 0 && state[k] == 0) {
            state[k] = 1;
            path.push_back(k);
            k = links_[k].parent_joint >= 0 ? joints_[links_[k].parent_joint].parent_link : -1;
        }
        if (k >= 0 && state[k] == 1) {
            /* the loop is path[from..]: name it parent -> child, at its last-written joint */
            size_t from = 0;
            while (path[from] != k) ++from;
            /* path[i + 1] is the parent of path[i], and k the parent of path.back() */
            std::string names = quoted(links_[k].name);
            int worst = -1;
            for (size_t i = path.size(); i-- > from;) {
                if (i > from) names += " -> " + quoted(links_[path[i]].name);
                int jj = links_[path[i]].parent_joint;
                if (worst < 0 || joints_[jj].line > joints_[worst].line) worst = jj;
            }
            names += " -> " + quoted(links_[k].name);
            return fail(joints_[worst].line, "joint " + quoted(joints_[worst].name),
                        "kinematic loop " + names + " (the links have no root)");
        }
        for (int i : path) state[i] = 2;
    }
    int root = -1;
    for (size_t i = 0; i < links_.size(); ++i) {
        if (links_[i].parent_joint >= 0) continue;
        if (root >= 0)
            return fail(links_[i].line, "link " + quoted(links_[i].name),
                        "a second root link (no joint has it as child; the root is " +
                            quoted(links_[root].name) + " at line " +
                            std::to_string(links_[root].line) + ")");
        root = (int)i;
    }
    return true;
}

bool Reader::read_points(const TiXmlElement *robot)
{
    for (const TiXmlElement *el = robot->FirstChildElement("occ:point"); el;
         el = el->NextSiblingElement("occ:point"))
        if (!read_point(el)) return false;
    return true;
}

bool Reader::read_point(const TiXmlElement *el)
{
    PointX p;
    std::string name;
    p.d.line = el->Row();
    if (!name_of(el, &name)) return false;
    auto l = link_index_.find(name);
    if (l != link_index_.end())
        return fail_at(el, "name already used by link " + quoted(name) + " at line " +
                               std::to_string(links_[l->second].line));
    auto q = point_index_.find(name);
    if (q != point_index_.end())
        return fail_at(el, "duplicate occ:point name (first defined at line " +
                               std::to_string(points_[q->second].d.line) + ")");
    const char *link = el->Attribute("link");
    if (!link) return fail_at(el, "<occ:point> needs attribute 'link'");
    if (link_index_.find(link) == link_index_.end())
        return fail_at(el, "link " + shown(link) + " does not exist");
    if (!numbers(el, "xyz", 3, p.d.xyz, true)) return false;
    copy_name(p.d.name, sizeof p.d.name, name);
    copy_name(p.d.link, sizeof p.d.link, link);
    point_index_[name] = (int)points_.size();
    points_.push_back(p);
    return true;
}

/* ---- step 3e: the muscles ---- */

bool Reader::read_muscles(const TiXmlElement *robot)
{
    for (const TiXmlElement *el = robot->FirstChildElement("occ:muscle"); el;
         el = el->NextSiblingElement("occ:muscle"))
        if (!read_muscle(el)) return false;
    return true;
}

/* Parameters start from occ_muscle_params_default() with a rigid tendon (the format's
 * default), take the attributes and curve elements given, then must pass occ_muscle_init. */
bool Reader::read_muscle(const TiXmlElement *el)
{
    MuscleX m;
    std::string name;
    m.d.line = el->Row();
    if (!name_of(el, &name) || !check_muscle_name(el, name)) return false;
    occ_muscle_params &p = m.d.params;
    p = occ_muscle_params_default();
    copy_name(p.name, sizeof p.name, name);
    p.ignore_tendon_compliance = 1;
    if (!read_params(el, muscle_attrs(), kRequiredMuscleAttrs, &p) || !read_tendon(el, &p))
        return false;
    for (const CurveElement &c : curve_elements()) {
        const TiXmlElement *curve = only_child(el, c.tag, false);
        if (!err_.empty()) return false;
        if (curve && !read_params(curve, c.attrs, 0, &p)) return false;
    }
    if (!read_vias(el, &m) || !check_muscle_params(el, p)) return false;
    copy_name(m.d.name, sizeof m.d.name, name);
    m.d.n_via = (int)m.via.size();
    muscle_index_[name] = (int)muscles_.size();
    muscles_.push_back(std::move(m));
    return true;
}

/* Muscle names are unique among muscles and distinct from link and point names. */
bool Reader::check_muscle_name(const TiXmlElement *el, const std::string &name)
{
    auto l = link_index_.find(name);
    if (l != link_index_.end())
        return fail_at(el, "name already used by link " + quoted(name) + " at line " +
                               std::to_string(links_[l->second].line));
    auto q = point_index_.find(name);
    if (q != point_index_.end())
        return fail_at(el, "name already used by occ:point " + quoted(name) + " at line " +
                               std::to_string(points_[q->second].d.line));
    auto m = muscle_index_.find(name);
    if (m != muscle_index_.end())
        return fail_at(el, "duplicate occ:muscle name (first defined at line " +
                               std::to_string(muscles_[m->second].d.line) + ")");
    return true;
}

/* The number attributes of el that are present, each into its field of p; the first
 * n_required of attrs must be present. */
bool Reader::read_params(const TiXmlElement *el, const std::vector<ParamAttr> &attrs,
                         size_t n_required, occ_muscle_params *p)
{
    for (size_t i = 0; i < attrs.size(); ++i) {
        double *field = reinterpret_cast<double *>(reinterpret_cast<char *>(p) + attrs[i].offset);
        if (!numbers(el, attrs[i].name, 1, field, i < n_required)) return false;
    }
    return true;
}

bool Reader::read_tendon(const TiXmlElement *el, occ_muscle_params *p)
{
    const char *t = el->Attribute("tendon");
    if (!t) return true;
    if (std::string(t) == "rigid") p->ignore_tendon_compliance = 1;
    else if (std::string(t) == "compliant") p->ignore_tendon_compliance = 0;
    else return fail_at(el, "<occ:muscle> tendon " + shown(t) + " is not 'rigid' or 'compliant'");
    return true;
}

/* The path: two or more <occ:via>, in file order, no two consecutive ones on the same point
 * (a zero-length segment has no direction to pull along). */
bool Reader::read_vias(const TiXmlElement *el, MuscleX *m)
{
    for (const TiXmlElement *v = el->FirstChildElement("occ:via"); v;
         v = v->NextSiblingElement("occ:via")) {
        occ_via_desc via{};
        if (!read_via(v, &via)) return false;
        if (!m->via.empty()) {
            const occ_via_desc &prev = m->via.back();
            bool same = std::strcmp(prev.link, via.link) == 0 && prev.xyz[0] == via.xyz[0] &&
                        prev.xyz[1] == via.xyz[1] && prev.xyz[2] == via.xyz[2];
            if (same)
                return fail_at(v, "<occ:via> is on the same point as the previous one (line " +
                                      std::to_string(prev.line) + "): consecutive vias must differ");
        }
        m->via.push_back(via);
    }
    if (m->via.size() < 2)
        return fail_at(el, "<occ:muscle> needs at least 2 <occ:via> (its path), got " +
                               std::to_string(m->via.size()));
    return true;
}

bool Reader::read_via(const TiXmlElement *el, occ_via_desc *v)
{
    v->line = el->Row();
    const char *link = el->Attribute("link");
    if (!link) return fail_at(el, "<occ:via> needs attribute 'link'");
    if (link_index_.find(link) == link_index_.end())
        return fail_at(el, "link " + shown(link) + " does not exist");
    if (!numbers(el, "xyz", 3, v->xyz, true)) return false;
    copy_name(v->link, sizeof v->link, link);
    return true;
}

/* occ_muscle_init(_like) is the authority on the parameter ranges; its message starts with
 * "muscle 'NAME': ", which the owner of our message already says. */
bool Reader::check_muscle_params(const TiXmlElement *el, const occ_muscle_params &p)
{
    char why[512] = "";
    if (occ_muscle_init_like(checking_.get(), &p, checked_.get(), why, sizeof why) == OCC_MUSCLE_OK) {
        if (!checked_) checked_.reset(new occ_muscle());
        std::swap(checked_, checking_);
        return true;
    }
    std::string rule = why;
    std::string prefix = "muscle " + quoted(p.name) + ": ";
    if (rule.compare(0, prefix.size(), prefix) == 0) rule.erase(0, prefix.size());
    if (rule.empty()) rule = "the muscle parameters are not valid";
    return fail_at(el, rule);
}

/* ---- step 4: urdfdom, and the desc ---- */

bool Reader::parse_with_urdfdom(urdf::ModelInterfaceSharedPtr *model)
{
    std::string log;
    {
        ConsoleCapture capture(&log);
        *model = urdf::parseURDF(text_);
    }
    if (*model) return true;
    return fail(robot_line_, "robot " + quoted(robot_name_),
                "urdfdom rejected the file: " + (log.empty() ? std::string("(no message)") : log));
}

/* calloc'd arrays, so that occ_model_desc_free (plain free) owns them; throws bad_alloc,
 * which the API boundary turns into an error. */
template <class T> T *alloc_array(size_t n)
{
    if (n == 0) return nullptr;
    T *p = static_cast<T *>(std::calloc(n, sizeof(T)));
    if (!p) throw std::bad_alloc();
    return p;
}

template <class T> T *copy_array(const std::vector<T> &v)
{
    T *p = alloc_array<T>(v.size());
    if (p) std::memcpy(p, v.data(), v.size() * sizeof(T));
    return p;
}

bool Reader::fill_geom(const urdf::Collision &c, const GeomX &x, occ_geom_desc *g)
{
    g->line = x.line;
    std::snprintf(g->name, sizeof g->name, "%s", x.name.c_str());
    pose_from(c.origin, &g->origin);
    const urdf::Geometry *geom = c.geometry.get();
    if (!geom) return fail(x.line, "", "urdfdom returned a collision without geometry");
    switch (geom->type) {
    case urdf::Geometry::BOX: {
        const auto *b = static_cast<const urdf::Box *>(geom);
        g->kind = OCC_GEOM_BOX;
        g->size[0] = b->dim.x, g->size[1] = b->dim.y, g->size[2] = b->dim.z;
        break;
    }
    case urdf::Geometry::SPHERE:
        g->kind = OCC_GEOM_SPHERE;
        g->radius = static_cast<const urdf::Sphere *>(geom)->radius;
        break;
    case urdf::Geometry::CYLINDER: {
        const auto *cy = static_cast<const urdf::Cylinder *>(geom);
        g->kind = x.capsule ? OCC_GEOM_CAPSULE : OCC_GEOM_CYLINDER;
        g->radius = cy->radius, g->length = cy->length;
        break;
    }
    case urdf::Geometry::MESH: {
        const auto *m = static_cast<const urdf::Mesh *>(geom);
        g->kind = OCC_GEOM_MESH;
        copy_name(g->mesh_path, sizeof g->mesh_path, x.mesh_path);
        g->mesh_scale[0] = m->scale.x, g->mesh_scale[1] = m->scale.y, g->mesh_scale[2] = m->scale.z;
        g->n_vertices = (int)(x.vertices.size() / 3);
        g->vertices = copy_array(x.vertices);
        g->n_triangles = (int)(x.triangles.size() / 3);
        g->triangles = copy_array(x.triangles);
        break;
    }
    }
    return true;
}

bool Reader::fill_link(const urdf::ModelInterface &model, const LinkX &x, occ_link_desc *l)
{
    copy_name(l->name, sizeof l->name, x.name);
    l->line = x.line;
    urdf::LinkConstSharedPtr link = model.getLink(x.name);
    /* our walk and urdfdom's read the same text; disagreement would be a bug, not user error */
    if (!link || !link->inertial || link->collision_array.size() != x.geoms.size())
        return fail(x.line, "link " + quoted(x.name), "urdfdom read this link differently (internal error)");
    const urdf::Inertial &in = *link->inertial;
    l->mass = in.mass;
    pose_from(in.origin, &l->inertial_origin);
    double I[6] = {in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
    std::memcpy(l->inertia, I, sizeof I);
    l->geoms = alloc_array<occ_geom_desc>(x.geoms.size());
    for (size_t i = 0; i < x.geoms.size(); ++i) {
        l->n_geoms = (int)i + 1; /* counted first, so that a failure inside frees it too */
        if (!fill_geom(*link->collision_array[i], x.geoms[i], &l->geoms[i])) return false;
    }
    return true;
}

bool Reader::fill_joint(const urdf::ModelInterface &model, const JointX &x, occ_joint_desc *j)
{
    copy_name(j->name, sizeof j->name, x.name);
    j->line = x.line;
    urdf::JointConstSharedPtr joint = model.getJoint(x.name);
    if (!joint) return fail(x.line, "joint " + quoted(x.name), "urdfdom lost this joint (internal error)");
    copy_name(j->parent, sizeof j->parent, joint->parent_link_name);
    copy_name(j->child, sizeof j->child, joint->child_link_name);
    pose_from(joint->parent_to_joint_origin_transform, &j->origin);
    switch (joint->type) {
    case urdf::Joint::FIXED: j->kind = OCC_JOINT_FIXED; break;
    case urdf::Joint::REVOLUTE: j->kind = OCC_JOINT_REVOLUTE; break;
    case urdf::Joint::CONTINUOUS: j->kind = OCC_JOINT_CONTINUOUS; break;
    case urdf::Joint::PRISMATIC: j->kind = OCC_JOINT_PRISMATIC; break;
    case urdf::Joint::FLOATING:
        j->kind = x.ext == Ext::Spherical ? OCC_JOINT_SPHERICAL
                  : x.ext == Ext::Bushing ? OCC_JOINT_BUSHING
                                          : OCC_JOINT_FLOATING;
        break;
    default: return fail(x.line, "joint " + quoted(x.name), "urdfdom read an unsupported joint type (internal error)");
    }
    bool one_dof = j->kind == OCC_JOINT_REVOLUTE || j->kind == OCC_JOINT_CONTINUOUS ||
                   j->kind == OCC_JOINT_PRISMATIC;
    if (one_dof) {
        const urdf::Vector3 &a = joint->axis;
        double n = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
        j->axis[0] = a.x / n, j->axis[1] = a.y / n, j->axis[2] = a.z / n;
    }
    if ((j->kind == OCC_JOINT_REVOLUTE || j->kind == OCC_JOINT_PRISMATIC) && joint->limits) {
        j->has_limit = 1;
        j->lower = joint->limits->lower, j->upper = joint->limits->upper;
    }
    copy_name(j->euler_order, sizeof j->euler_order, x.order);
    j->passive = alloc_array<occ_passive_desc>(x.passive.size());
    for (size_t i = 0; i < x.passive.size(); ++i) {
        j->passive[i] = x.passive[i].d;
        j->passive[i].points = nullptr;
        j->n_passive = (int)i + 1;
        j->passive[i].points = copy_array(x.passive[i].points);
    }
    return true;
}

bool Reader::fill(const urdf::ModelInterface &model, occ_model_desc *d)
{
    copy_name(d->file, sizeof d->file, file_);
    copy_name(d->name, sizeof d->name, robot_name_);
    d->links = alloc_array<occ_link_desc>(links_.size());
    for (size_t i = 0; i < links_.size(); ++i) {
        d->n_links = (int)i + 1;
        if (!fill_link(model, links_[i], &d->links[i])) return false;
    }
    d->joints = alloc_array<occ_joint_desc>(joints_.size());
    for (size_t i = 0; i < joints_.size(); ++i) {
        d->n_joints = (int)i + 1;
        if (!fill_joint(model, joints_[i], &d->joints[i])) return false;
    }
    d->points = alloc_array<occ_point_desc>(points_.size());
    d->n_points = (int)points_.size();
    for (size_t i = 0; i < points_.size(); ++i) d->points[i] = points_[i].d;
    fill_muscles(d);
    return true;
}

void Reader::fill_muscles(occ_model_desc *d)
{
    d->muscles = alloc_array<occ_muscle_desc>(muscles_.size());
    for (size_t i = 0; i < muscles_.size(); ++i) {
        d->muscles[i] = muscles_[i].d;
        d->muscles[i].via = nullptr;
        d->n_muscles = (int)i + 1; /* counted first, so that a failed allocation frees it too */
        d->muscles[i].via = copy_array(muscles_[i].via);
    }
}

bool Reader::run(occ_model_desc **out)
{
    TiXmlDocument doc;
    if (!read_text() || !parse_xml(&doc)) return false;
    const TiXmlElement *robot = doc.RootElement();
    if (!check_robot(robot) || !read_links(robot) || !read_joints(robot) || !check_tree() ||
        !read_points(robot) || !read_muscles(robot))
        return false;
    urdf::ModelInterfaceSharedPtr model;
    if (!parse_with_urdfdom(&model)) return false;
    std::unique_ptr<occ_model_desc, void (*)(occ_model_desc *)> d(alloc_array<occ_model_desc>(1),
                                                                  occ_model_desc_free);
    if (!fill(*model, d.get())) return false;
    *out = d.release();
    return true;
}

void set_error(char *err, size_t errlen, const std::string &msg)
{
    if (err && errlen > 0) std::snprintf(err, errlen, "%s", msg.c_str());
}

/* console_bridge's handler and assimp's last-error string are process-wide: one read at a time */
std::mutex &read_mutex()
{
    static std::mutex m;
    return m;
}

} // namespace

extern "C" occ_model_desc *occ_read_urdf(const char *path, char *err, size_t errlen)
{
    set_error(err, errlen, "");
    if (!path) {
        set_error(err, errlen, "(null): no model file given");
        return nullptr;
    }
    try {
        std::lock_guard<std::mutex> lock(read_mutex());
        Reader reader(path);
        occ_model_desc *desc = nullptr;
        if (reader.run(&desc)) return desc;
        set_error(err, errlen, reader.error());
    } catch (const std::bad_alloc &) {
        set_error(err, errlen, std::string(path) + ": out of memory while reading the model");
    } catch (const std::exception &e) {
        set_error(err, errlen, std::string(path) + ": unexpected error while reading the model: " + e.what());
    } catch (...) {
        set_error(err, errlen, std::string(path) + ": unexpected error while reading the model");
    }
    return nullptr;
}

extern "C" void occ_model_desc_free(occ_model_desc *desc)
{
    if (!desc) return;
    for (int i = 0; i < desc->n_links; ++i) {
        occ_link_desc *l = &desc->links[i];
        for (int g = 0; g < l->n_geoms; ++g) {
            std::free(l->geoms[g].vertices);
            std::free(l->geoms[g].triangles);
        }
        std::free(l->geoms);
    }
    for (int i = 0; i < desc->n_joints; ++i) {
        for (int p = 0; p < desc->joints[i].n_passive; ++p) std::free(desc->joints[i].passive[p].points);
        std::free(desc->joints[i].passive);
    }
    for (int i = 0; i < desc->n_muscles; ++i) std::free(desc->muscles[i].via);
    std::free(desc->links);
    std::free(desc->joints);
    std::free(desc->points);
    std::free(desc->muscles);
    std::free(desc);
}
