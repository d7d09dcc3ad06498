// swarmsim — pictures with OpenSceneGraph (render.h).
//
// The scene graph mirrors Simulation::drawItems(): one MatrixTransform with a
// coloured ShapeDrawable per body, keyed by the body's stable key, updated from
// the simulation before every frame. A window uses an orbit manipulator; the
// offscreen mode renders into a pbuffer and reads the colour buffer into an
// osg::Image (works under Xvfb with Mesa; DESIGN.md pitfalls: the traits read
// DISPLAY and fill undefined screen details with the default screen).
#include "render.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <osg/Geode>
#include <osg/Geometry>
#include <osg/Image>
#include <osg/Light>
#include <osg/LightSource>
#include <osg/LineWidth>
#include <osg/Material>
#include <osg/MatrixTransform>
#include <osg/ShapeDrawable>
#include <osgDB/WriteFile>
#include <osgGA/GUIEventHandler>
#include <osgGA/OrbitManipulator>
#include <osgText/Text>
#include <osgViewer/Viewer>
#include <unordered_map>
#include <unordered_set>

#include "annevo/error.h"
#include "annevo/files.h"

namespace sim {

namespace {

// The window's keys (render.h, Renderer::Controls).
class KeyHandler : public osgGA::GUIEventHandler {
 public:
  explicit KeyHandler(Renderer::Controls& c) : c_(c) {}
  bool handle(const osgGA::GUIEventAdapter& ea, osgGA::GUIActionAdapter&) override {
    if (ea.getEventType() != osgGA::GUIEventAdapter::KEYDOWN) return false;
    switch (ea.getKey()) {
      case 'p':
        c_.paused = !c_.paused;
        c_.steps = 0;
        return true;
      case 's':
      case 'n':
        if (c_.paused) ++c_.steps;
        return true;
      case '+':
      case '=':
        c_.speed = c_.speed == 0 ? 0 : std::min(c_.speed * 2, 1024.0);
        return true;
      case '-':
        c_.speed = c_.speed == 0 ? 1024.0 : std::max(c_.speed / 2, 1.0 / 64);
        return true;
      case '0':
        c_.speed = 0;
        return true;
      default:
        return false;
    }
  }

 private:
  Renderer::Controls& c_;
};

osg::ref_ptr<osgText::Text> makeText(float size, const osg::Vec4& color) {
  osg::ref_ptr<osgText::Text> t = new osgText::Text;
  t->setCharacterSize(size);
  t->setColor(color);
  t->setDataVariance(osg::Object::DYNAMIC);
  return t;
}

}  // namespace

struct Renderer::Impl {
  Simulation& sim;
  Mode mode;
  RenderOptions options;
  osg::ref_ptr<osgViewer::Viewer> viewer;
  osg::ref_ptr<osg::Group> root, bodies;
  std::unordered_map<std::uint64_t, osg::ref_ptr<osg::MatrixTransform>> nodes;
  osg::ref_ptr<osg::Geometry> rays;
  osg::ref_ptr<osg::Vec3Array> rayVertices;
  osg::ref_ptr<osg::Vec4Array> rayColors;
  osg::ref_ptr<osg::DrawArrays> rayPrimitive;
  osg::ref_ptr<osg::Image> image;
  osg::Vec3d eye, center, up{0, 0, 1};
  // The window's head-up display: clock and keys, and the robots' names.
  Controls controls;
  osg::ref_ptr<osgText::Text> clock;
  osg::ref_ptr<osg::Geode> labels;
  std::vector<osg::ref_ptr<osgText::Text>> names;

  Impl(Simulation& s, Mode m, RenderOptions o) : sim(s), mode(m), options(o) {}

  static osg::Matrixd toMatrix(const DrawItem& d) {
    // OSG matrices act on row vectors: the rotation goes in transposed.
    const double* R = d.rotation;
    return osg::Matrixd(R[0], R[3], R[6], 0, R[1], R[4], R[7], 0, R[2], R[5], R[8], 0, d.position.x, d.position.y,
                        d.position.z, 1);
  }

  osg::ref_ptr<osg::MatrixTransform> makeNode(const DrawItem& d) {
    osg::ref_ptr<osg::Shape> shape;
    switch (d.shape) {
      case DrawItem::Shape::Box: shape = new osg::Box(osg::Vec3(), d.size.x, d.size.y, d.size.z); break;
      case DrawItem::Shape::Cylinder: shape = new osg::Cylinder(osg::Vec3(), d.size.x, d.size.z); break;
      case DrawItem::Shape::Sphere: shape = new osg::Sphere(osg::Vec3(), d.size.x); break;
    }
    osg::ref_ptr<osg::TessellationHints> hints = new osg::TessellationHints;
    hints->setDetailRatio(1.0f);
    osg::ref_ptr<osg::ShapeDrawable> drawable = new osg::ShapeDrawable(shape.get(), hints.get());
    drawable->setColor(osg::Vec4(d.color.r, d.color.g, d.color.b, 1.0));
    osg::ref_ptr<osg::Geode> geode = new osg::Geode;
    geode->addDrawable(drawable.get());
    osg::ref_ptr<osg::MatrixTransform> t = new osg::MatrixTransform;
    t->addChild(geode.get());
    return t;
  }

  void sync() {
    const auto items = sim.drawItems();
    std::unordered_set<std::uint64_t> seen;
    for (const auto& d : items) {
      seen.insert(d.key);
      auto it = nodes.find(d.key);
      if (it == nodes.end()) {
        auto node = makeNode(d);
        bodies->addChild(node.get());
        it = nodes.emplace(d.key, node).first;
      }
      it->second->setMatrix(toMatrix(d));
    }
    for (auto it = nodes.begin(); it != nodes.end();) {
      if (!seen.count(it->first)) {
        bodies->removeChild(it->second.get());
        it = nodes.erase(it);
      } else {
        ++it;
      }
    }
    if (options.showRays) {
      const auto r = sim.sensorRays();
      rayVertices->clear();
      rayColors->clear();
      for (const auto& ray : r) {
        const osg::Vec4 c = ray.link  ? osg::Vec4(0.1, 0.8, 1, 1)
                            : ray.hit ? osg::Vec4(1, 0.1, 0.1, 1)
                                      : osg::Vec4(1, 0.9, 0.2, 1);
        rayVertices->push_back(osg::Vec3(ray.from.x, ray.from.y, ray.from.z));
        rayVertices->push_back(osg::Vec3(ray.to.x, ray.to.y, ray.to.z));
        rayColors->push_back(c);
        rayColors->push_back(c);
      }
      rayPrimitive->setCount(static_cast<GLsizei>(rayVertices->size()));
      rayVertices->dirty();
      rayColors->dirty();
      rays->dirtyBound();
      rays->dirtyDisplayList();
    }
  }

  void buildScene() {
    root = new osg::Group;
    bodies = new osg::Group;
    root->addChild(bodies.get());
    // One directional light from above, slightly from the front-left, plus ambient.
    osg::ref_ptr<osg::Light> light = new osg::Light;
    light->setLightNum(0);
    light->setPosition(osg::Vec4(0.25, -0.35, 1.0, 0.0));
    light->setAmbient(osg::Vec4(0.45, 0.45, 0.45, 1));
    light->setDiffuse(osg::Vec4(0.75, 0.75, 0.75, 1));
    light->setSpecular(osg::Vec4(0.1, 0.1, 0.1, 1));
    osg::ref_ptr<osg::LightSource> source = new osg::LightSource;
    source->setLight(light.get());
    source->setReferenceFrame(osg::LightSource::ABSOLUTE_RF);
    root->addChild(source.get());
    osg::StateSet* state = root->getOrCreateStateSet();
    state->setMode(GL_LIGHTING, osg::StateAttribute::ON);
    state->setMode(GL_LIGHT0, osg::StateAttribute::ON);
    state->setMode(GL_DEPTH_TEST, osg::StateAttribute::ON);
    state->setMode(GL_NORMALIZE, osg::StateAttribute::ON);
    // Vertex colours (the bodies' colours) drive ambient and diffuse.
    osg::ref_ptr<osg::Material> material = new osg::Material;
    material->setColorMode(osg::Material::AMBIENT_AND_DIFFUSE);
    material->setSpecular(osg::Material::FRONT_AND_BACK, osg::Vec4(0.15, 0.15, 0.15, 1));
    material->setShininess(osg::Material::FRONT_AND_BACK, 24);
    state->setAttributeAndModes(material.get(), osg::StateAttribute::ON);
    if (options.showRays) {
      rays = new osg::Geometry;
      rayVertices = new osg::Vec3Array;
      rayColors = new osg::Vec4Array;
      rays->setVertexArray(rayVertices.get());
      rays->setColorArray(rayColors.get(), osg::Array::BIND_PER_VERTEX);
      rayPrimitive = new osg::DrawArrays(GL_LINES, 0, 0);
      rays->addPrimitiveSet(rayPrimitive.get());
      rays->setUseDisplayList(false);
      rays->setUseVertexBufferObjects(true);
      rays->setDataVariance(osg::Object::DYNAMIC);
      osg::ref_ptr<osg::Geode> g = new osg::Geode;
      g->addDrawable(rays.get());
      g->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
      g->getOrCreateStateSet()->setAttribute(new osg::LineWidth(2.0f));
      root->addChild(g.get());
    }
    // Camera above the arena at an angle, looking at its centre.
    const Bounds b = sim.gameManager().arenaBounds();
    const double size = std::max(b.maxX - b.minX, b.maxY - b.minY);
    center = osg::Vec3d((b.minX + b.maxX) / 2, (b.minY + b.maxY) / 2, 0);
    eye = center + osg::Vec3d(0, -0.95 * size, 1.05 * size);
  }

  void open() {
    const char* display = std::getenv("DISPLAY");
    if (!display) throw annevo::UserError("pictures need an X display and DISPLAY is unset; run under xvfb-run -a");
    osg::ref_ptr<osg::GraphicsContext::Traits> traits = new osg::GraphicsContext::Traits;
    traits->readDISPLAY();
    traits->setUndefinedScreenDetailsToDefaultScreen();
    traits->x = 40;
    traits->y = 40;
    traits->width = options.width;
    traits->height = options.height;
    traits->red = traits->green = traits->blue = 8;
    traits->alpha = 0;  // Xvfb at depth 24 has no visual with alpha
    traits->depth = 24;
    traits->samples = mode == Mode::Offscreen ? 0 : 4;
    traits->pbuffer = mode == Mode::Offscreen;
    traits->doubleBuffer = mode == Mode::Window;
    traits->windowDecoration = mode == Mode::Window;
    traits->windowName = "swarmsim";
    osg::ref_ptr<osg::GraphicsContext> gc = osg::GraphicsContext::createGraphicsContext(traits.get());
    if (!gc || !gc->valid())
      throw annevo::UserError(std::string("cannot create an OpenGL ") + (mode == Mode::Offscreen ? "pbuffer" : "window") +
                              " on DISPLAY=" + display + "; expected a running X server (e.g. xvfb-run -a swarmsim ...)");
    buildScene();
    viewer = new osgViewer::Viewer;
    viewer->setThreadingModel(osgViewer::Viewer::SingleThreaded);
    viewer->setLightingMode(osg::View::NO_LIGHT);
    osg::Camera* camera = viewer->getCamera();
    camera->setGraphicsContext(gc.get());
    camera->setViewport(0, 0, options.width, options.height);
    camera->setProjectionMatrixAsPerspective(40.0, double(options.width) / options.height, 0.01, 100.0);
    camera->setClearColor(osg::Vec4(0.72, 0.8, 0.9, 1.0));
    const GLenum buffer = traits->doubleBuffer ? GL_BACK : GL_FRONT;
    camera->setDrawBuffer(buffer);
    camera->setReadBuffer(buffer);
    if (mode == Mode::Offscreen) {
      image = new osg::Image;
      image->allocateImage(options.width, options.height, 1, GL_RGBA, GL_UNSIGNED_BYTE);
      camera->attach(osg::Camera::COLOR_BUFFER, image.get());
    } else {
      osg::ref_ptr<osgGA::OrbitManipulator> orbit = new osgGA::OrbitManipulator;
      orbit->setHomePosition(eye, center, up);
      viewer->setCameraManipulator(orbit.get());
      viewer->addEventHandler(new KeyHandler(controls));
      buildHud();
    }
    viewer->setSceneData(root.get());
    viewer->realize();
    if (!viewer->isRealized()) throw annevo::UserError("the OpenGL viewer could not be realized");
  }

  // The corner text and a name above every robot (a window only).
  void buildHud() {
    osg::ref_ptr<osg::Camera> hud = new osg::Camera;
    hud->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
    hud->setProjectionMatrixAsOrtho2D(0, options.width, 0, options.height);
    hud->setViewMatrix(osg::Matrix::identity());
    hud->setClearMask(GL_DEPTH_BUFFER_BIT);
    hud->setRenderOrder(osg::Camera::POST_RENDER);
    hud->setAllowEventFocus(false);
    osg::ref_ptr<osg::Geode> g = new osg::Geode;
    g->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    clock = makeText(18, osg::Vec4(0.05, 0.05, 0.1, 1));
    clock->setPosition(osg::Vec3(10, options.height - 26, 0));
    g->addDrawable(clock.get());
    hud->addChild(g.get());
    root->addChild(hud.get());
    labels = new osg::Geode;
    labels->getOrCreateStateSet()->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    labels->getOrCreateStateSet()->setMode(GL_DEPTH_TEST, osg::StateAttribute::OFF);
    root->addChild(labels.get());
  }

  void syncHud() {
    char text[160];
    const char* speed = controls.speed == 0 ? "as fast as possible" : nullptr;
    char speedText[32];
    if (!speed) {
      std::snprintf(speedText, sizeof speedText, "%gx real time", controls.speed);
      speed = speedText;
    }
    std::snprintf(text, sizeof text, "t = %.2f s   %s%s\np: pause   s: one tick   + -: speed   0: fastest", sim.time(),
                  speed, controls.paused ? "   PAUSED" : "");
    clock->setText(text);
    const auto robots = sim.gameManager().robots();
    while (names.size() < robots.size()) {
      names.push_back(makeText(16, osg::Vec4(0.1, 0.1, 0.1, 1)));
      names.back()->setAxisAlignment(osgText::Text::SCREEN);
      names.back()->setCharacterSizeMode(osgText::Text::SCREEN_COORDS);
      names.back()->setAlignment(osgText::Text::CENTER_BOTTOM);
      labels->addDrawable(names.back().get());
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (i >= robots.size()) {
        names[i]->setText("");
        continue;
      }
      const Pose p = robots[i]->pose();
      names[i]->setText(robots[i]->name());
      names[i]->setPosition(osg::Vec3(p.x, p.y, p.z + 0.06));
    }
  }

  bool frame() {
    if (viewer->done()) return false;
    sync();
    if (clock) syncHud();
    if (mode == Mode::Offscreen) viewer->getCamera()->setViewMatrixAsLookAt(eye, center, up);
    viewer->frame();
    return !viewer->done();
  }
};

Renderer::Renderer(Simulation& simulation, Mode mode, RenderOptions options)
    : impl_(std::make_unique<Impl>(simulation, mode, options)) {
  impl_->open();
}

Renderer::~Renderer() = default;

bool Renderer::frame() { return impl_->frame(); }

Renderer::Controls& Renderer::controls() { return impl_->controls; }

void Renderer::writeScreenshot(const std::string& file) {
  if (impl_->mode != Mode::Offscreen)
    throw annevo::UserError("screenshots are taken by an offscreen renderer", file);
  impl_->frame();
  // Written beside `file` under a temporary name with the same extension
  // (osgDB picks the format from it), then renamed (docs/files.md).
  annevo::AtomicOutput out(file, "the picture", std::filesystem::path(file).extension().string());
  if (!osgDB::writeImageFile(*impl_->image, out.temporaryPath()))
    throw annevo::UserError("cannot write the picture; expected a writable path ending in .png", file);
  out.commit();
}

}  // namespace sim
