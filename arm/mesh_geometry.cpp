#include "arm/mesh_geometry.hpp"

#include <LinearMath/btConvexHullComputer.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <tuple>

namespace zerog {

namespace {

[[noreturn]] void Fail(const std::string& file, const std::string& why) {
  throw std::runtime_error("mesh '" + file + "': " + why);
}

// Newell's normal of a polygon (not unit): robust for any planar polygon.
Vec3 PolygonNormal(const std::vector<Vec3>& v, const int* idx, int n) {
  Vec3 normal = Vec3::Zero();
  for (int k = 0; k < n; ++k) {
    const Vec3& a = v[idx[k]];
    const Vec3& b = v[idx[(k + 1) % n]];
    normal += a.cross(b);
  }
  return normal;
}

// Appends the triangles of every mesh below `node`, in the file's frame.
void Collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& X_parent,
             std::map<std::tuple<double, double, double>, int>& weld, TriangleMesh& out) {
  const aiMatrix4x4 X = X_parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    std::vector<int> index(mesh.mNumVertices);
    for (unsigned i = 0; i < mesh.mNumVertices; ++i) {
      const aiVector3D p = X * mesh.mVertices[i];
      const auto key = std::make_tuple(double{p.x}, double{p.y}, double{p.z});
      auto [it, fresh] = weld.emplace(key, static_cast<int>(out.vertices_M.size()));
      if (fresh) out.vertices_M.emplace_back(p.x, p.y, p.z);
      index[i] = it->second;
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      out.triangles.push_back(
          {index[face.mIndices[0]], index[face.mIndices[1]], index[face.mIndices[2]]});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) Collect(scene, *node.mChildren[c], X, weld, out);
}

TriangleMesh ReadMesh(const std::filesystem::path& file) {
  Assimp::Importer importer;
  // URDF tools (rviz, Gazebo) take a COLLADA file's coordinates as they are written, in the
  // file's <unit>: no rotation to assimp's y-up convention.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                           aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    Fail(file.string(), std::string("not readable: ") + importer.GetErrorString());
  }
  TriangleMesh mesh;
  std::map<std::tuple<double, double, double>, int> weld;
  Collect(*scene, *scene->mRootNode, aiMatrix4x4(), weld, mesh);
  return mesh;
}

std::string Metres(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g m", v);
  return text;
}

}  // namespace

ConvexHull ComputeConvexHull(const std::vector<Vec3>& points) {
  if (points.size() < 4) throw std::runtime_error("fewer than 4 points: no volume");
  std::vector<double> xyz;
  xyz.reserve(3 * points.size());
  for (const Vec3& p : points) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  btConvexHullComputer computer;
  computer.compute(xyz.data(), 3 * static_cast<int>(sizeof(double)),
                   static_cast<int>(points.size()), 0.0, 0.0);
  // btConvexHullComputer decides on integer coordinates, the points rounded to a grid of 1/10216
  // of their largest extent, and reports its vertices at the grid's points. Each is moved back to
  // the input point it stands for (the nearest: the grid step is far below any two distinct
  // vertices of a mesh worth a hull), so the hull's vertices are the mesh's own.
  std::vector<int> by_x(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) by_x[i] = static_cast<int>(i);
  std::sort(by_x.begin(), by_x.end(), [&](int a, int b) { return points[a].x() < points[b].x(); });
  auto nearest = [&](const Vec3& q) {
    const auto mid = std::lower_bound(by_x.begin(), by_x.end(), q.x(),
                                      [&](int i, double x) { return points[i].x() < x; });
    double best = std::numeric_limits<double>::infinity();
    int best_i = by_x.front();
    for (auto it = mid; it != by_x.end() && points[*it].x() - q.x() < best; ++it) {
      if (const double d = (points[*it] - q).norm(); d < best) best = d, best_i = *it;
    }
    for (auto it = mid; it != by_x.begin() && q.x() - points[*(it - 1)].x() < best; --it) {
      if (const double d = (points[*(it - 1)] - q).norm(); d < best) best = d, best_i = *(it - 1);
    }
    return points[best_i];
  };
  auto vertices = std::make_shared<std::vector<Vec3>>();
  for (int i = 0; i < computer.vertices.size(); ++i) {
    const btVector3& v = computer.vertices[i];
    vertices->push_back(nearest(Vec3(v.x(), v.y(), v.z())));
  }
  Vec3 centre = Vec3::Zero();
  for (const Vec3& v : *vertices) centre += v;
  if (!vertices->empty()) centre /= static_cast<double>(vertices->size());

  auto faces = std::make_shared<std::vector<int>>();
  ConvexHull hull;
  double volume = 0.0;
  for (int f = 0; f < computer.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &computer.edges[computer.faces[f]];
    std::vector<int> face;
    const btConvexHullComputer::Edge* e = first;
    do {
      face.push_back(e->getSourceVertex());
      e = e->getNextEdgeOfFace();
    } while (e != first && face.size() <= static_cast<std::size_t>(vertices->size()));
    if (face.size() < 3) continue;
    const int n = static_cast<int>(face.size());
    Vec3 normal = PolygonNormal(*vertices, face.data(), n);
    const Vec3 mid = (*vertices)[face[0]];
    // Counter-clockwise from outside: the normal points away from the hull's interior.
    if (normal.dot(mid - centre) < 0.0) {
      std::reverse(face.begin(), face.end());
      normal = -normal;
    }
    // The cone from the centre over the face: (1/3) · area · height = (1/6) · |2A n̂| · h.
    volume += normal.dot(mid - centre) / 6.0;
    faces->push_back(n);
    faces->insert(faces->end(), face.begin(), face.end());
    ++hull.face_count;
  }
  if (hull.face_count < 4 || !(volume > 0.0)) {
    throw std::runtime_error("the points are flat: their hull has no volume");
  }
  hull.vertices_M = std::move(vertices);
  hull.faces = std::move(faces);
  hull.volume_m3 = volume;
  return hull;
}

bool IsClosed(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  if (uses.empty()) return false;
  return std::all_of(uses.begin(), uses.end(), [](const auto& u) { return u.second == 2; });
}

double MeshVolume(const TriangleMesh& mesh) {
  double six_v = 0.0;  // divergence theorem: sum of signed tetrahedra from the origin
  for (const auto& t : mesh.triangles) {
    six_v += mesh.vertices_M[t[0]].dot(mesh.vertices_M[t[1]].cross(mesh.vertices_M[t[2]]));
  }
  return std::abs(six_v) / 6.0;
}

double MaxOutside(const ConvexHull& hull, const std::vector<Vec3>& points) {
  double worst = -std::numeric_limits<double>::infinity();
  const std::vector<Vec3>& v = *hull.vertices_M;
  const std::vector<int>& f = *hull.faces;
  for (std::size_t i = 0; i < f.size(); i += f[i] + 1) {
    const Vec3 n = PolygonNormal(v, &f[i + 1], f[i]).normalized();
    const double d = n.dot(v[f[i + 1]]);
    for (const Vec3& p : points) worst = std::max(worst, n.dot(p) - d);
  }
  return worst;
}

TriangleMesh HullTriangles(const ConvexHull& hull) {
  TriangleMesh out;
  out.vertices_M = *hull.vertices_M;
  const std::vector<int>& f = *hull.faces;
  for (std::size_t i = 0; i < f.size(); i += f[i] + 1) {
    for (int k = 1; k + 1 < f[i]; ++k)
      out.triangles.push_back({f[i + 1], f[i + 1 + k], f[i + 2 + k]});
  }
  return out;
}

std::shared_ptr<const MeshGeometry> LoadMeshGeometry(const std::filesystem::path& file,
                                                     const Vec3& scale, bool with_hull) {
  static std::mutex mutex;
  static std::map<std::tuple<std::string, double, double, double, bool>,
                  std::shared_ptr<const MeshGeometry>>
      cache;
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(file, ec);
  const std::string name = ec ? file.string() : canonical.string();
  const auto key = std::make_tuple(name, scale.x(), scale.y(), scale.z(), with_hull);
  {
    const std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }

  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".stl" && ext != ".obj" && ext != ".dae") {
    Fail(file.string(), "not an STL, OBJ or COLLADA (.dae) file");
  }
  // A FIFO or a device is refused unread, as every file a scene names (docs/reliability.md).
  if (!std::filesystem::is_regular_file(file, ec)) Fail(file.string(), "not a regular file");
  if (!scale.allFinite() || (scale.array() == 0.0).any()) {
    Fail(file.string(), "scale must be finite and nonzero on every axis");
  }

  auto g = std::make_shared<MeshGeometry>();
  g->file = name;
  g->scale = scale;
  g->mesh = ReadMesh(file);
  if (g->mesh.triangles.empty()) Fail(file.string(), "has no triangles");
  for (Vec3& v : g->mesh.vertices_M) v = v.cwiseProduct(scale);
  g->closed = IsClosed(g->mesh);
  g->mesh_volume_m3 = MeshVolume(g->mesh);
  if (!with_hull) {
    const std::lock_guard<std::mutex> lock(mutex);
    return cache.emplace(key, std::move(g)).first->second;
  }
  try {
    g->hull = ComputeConvexHull(g->mesh.vertices_M);
  } catch (const std::runtime_error& e) {
    Fail(file.string(), e.what());
  }

  // The hull check. Decided on Bullet's grid (1/10216 of the largest extent, see
  // ComputeConvexHull), the hull may leave out a vertex that is within a grid step of a face's
  // plane: two steps is the tolerance (0.2 mm on a 1 m link, below contact depths).
  Vec3 lo = g->mesh.vertices_M.front(), hi = lo;
  for (const Vec3& v : g->mesh.vertices_M) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double tolerance_m = 2.0 * (hi - lo).maxCoeff() / 10216.0;
  g->max_vertex_outside_m = std::max(0.0, MaxOutside(g->hull, g->mesh.vertices_M));
  if (g->max_vertex_outside_m > tolerance_m) {
    Fail(file.string(), "its convex hull leaves a vertex " + Metres(g->max_vertex_outside_m) +
                            " outside (tolerance " + Metres(tolerance_m) + ")");
  }
  // A closed mesh lies inside its hull: its volume cannot exceed the hull's, beyond what the
  // vertices left out within the tolerance add (a shell of the tolerance's thickness).
  const double area_bound_m2 =
      2.0 * ((hi - lo).x() * (hi - lo).y() + (hi - lo).y() * (hi - lo).z() +
             (hi - lo).z() * (hi - lo).x());
  if (g->closed && g->mesh_volume_m3 > g->hull.volume_m3 + tolerance_m * area_bound_m2) {
    char text[160];
    std::snprintf(text, sizeof text, "its volume %.6g m^3 exceeds its convex hull's %.6g m^3",
                  g->mesh_volume_m3, g->hull.volume_m3);
    Fail(file.string(), text);
  }

  const std::lock_guard<std::mutex> lock(mutex);
  return cache.emplace(key, std::move(g)).first->second;
}

}  // namespace zerog
