// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/leaf_panel.h"

#include <algorithm>
#include <filesystem>

#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QVBoxLayout>

#include "core/image_io.h"
#include "core/session.h"
#include "devices/acquisition/leaf_imaging.h"
#include "ui/leaf_image_view.h"

namespace phenoarm::ui {
namespace {

QString callText(const std::string& call, std::optional<double> p) {
  const QString name = call == "positive"    ? QObject::tr("POSITIVE (infected)")
                       : call == "negative"  ? QObject::tr("negative (healthy)")
                       : call == "uncertain" ? QObject::tr("uncertain (send to the ELISA)")
                                             : QString::fromStdString(call);
  return p ? QObject::tr("%1, p(infected) = %2").arg(name).arg(*p, 0, 'f', 2) : name;
}

/// An Image8 (RGB) as a QImage that owns its pixels.
QImage toQImage(const core::Image8& img) {
  if (img.channels != 3) return {};
  return QImage(img.pixels.data(), img.width, img.height, img.width * 3, QImage::Format_RGB888)
      .copy();
}

}  // namespace

LeafPanel::LeafPanel(QWidget* parent) : QWidget(parent) {
  leaves_ = new QComboBox(this);
  leaves_->setObjectName(QStringLiteral("leaf_selector"));
  leaves_->setToolTip(tr("The leaf the buttons work on; the top leaf is listed first."));
  auto button = [this](const QString& label, const char* name, const QString& tip) {
    auto* b = new QPushButton(label, this);
    b->setObjectName(QLatin1String(name));
    b->setToolTip(tip);
    return b;
  };
  acquire_ = button(tr("Acquire"), "leaf_acquire",
                    tr("Locate the leaf target: its centre frame and the DSLR pose 200 mm off it, "
                       "checked against the arm's reach and the safety volume. Nothing moves."));
  image_ =
      button(tr("Take color image"), "leaf_take_image",
             tr("Move the DSLR to the leaf, take a colour image and record it in the session."));
  diagnose_ = button(tr("Diagnose"), "leaf_diagnose",
                     tr("Call the session's leaf images infected or healthy (Settings > Diagnosis "
                        "model) and write the call to results/traits.json."));
  grip_ =
      button(tr("Gripping"), "leaf_grip",
             tr("Bring the gripper to the leaf centre along its normal, close, open and retreat."));
  view_ = new LeafImageView(this);
  action_ = new QLabel(this);
  action_->setWordWrap(true);
  // Wrapped labels get one line from the layout unless they ask for their height.
  action_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Minimum);
  action_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  diagnosis_ = new QLabel(this);
  diagnosis_->setWordWrap(true);
  diagnosis_->setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Minimum);
  diagnosis_->setTextInteractionFlags(Qt::TextSelectableByMouse);

  auto* buttons = new QGridLayout;
  buttons->addWidget(acquire_, 0, 0);
  buttons->addWidget(image_, 0, 1);
  buttons->addWidget(diagnose_, 1, 0);
  buttons->addWidget(grip_, 1, 1);
  auto* pick = new QHBoxLayout;
  pick->addWidget(new QLabel(tr("Leaf:"), this));
  pick->addWidget(leaves_, 1);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addLayout(pick);
  layout->addLayout(buttons);
  layout->addWidget(view_, 1);
  layout->addWidget(action_);
  layout->addWidget(diagnosis_);

  connect(leaves_, &QComboBox::currentIndexChanged, this, [this] {
    showLeafImage(selectedLeaf());
    syncButtons();
    emit leafChosen(selectedLeaf());
  });
  connect(acquire_, &QPushButton::clicked, this,
          [this] { emit actionRequested(LeafAction::Locate); });
  connect(image_, &QPushButton::clicked, this, [this] { emit actionRequested(LeafAction::Image); });
  connect(grip_, &QPushButton::clicked, this, [this] { emit actionRequested(LeafAction::Probe); });
  connect(diagnose_, &QPushButton::clicked, this, &LeafPanel::diagnoseRequested);
  setSession(QString(), nullptr);
}

void LeafPanel::setSession(const QString& dir, const core::TraitsDocument* traits) {
  session_dir_ = dir;
  processed_ = traits != nullptr;
  {
    const QSignalBlocker block(leaves_);
    leaves_->clear();
    if (traits) {
      // As leaf imaging takes them: the whorl last (rolled, with no flat centre, its image and
      // probe are the least reliable).
      const auto& leaves = traits->traits.leaves;
      for (const int index : devices::leafImagingOrder(traits->traits)) {
        const auto l = std::find_if(leaves.begin(), leaves.end(),
                                    [&](const auto& x) { return x.index == index; });
        const QString note = l->whorl                ? tr(" (whorl, rolled)")
                             : leaves_->count() == 0 ? tr(" (top)")
                                                     : QString();
        leaves_->addItem(tr("Leaf %1%2").arg(index).arg(note), index);
      }
    }
  }
  readLeafImages();
  action_->setText(dir.isEmpty() ? tr("No session open.")
                   : traits      ? QString()
                            : tr("Not processed yet: the leaves are found by Process 3D data."));
  if (traits)
    showDiagnosis(traits->diagnosis);
  else
    diagnosis_->clear();
  showLeafImage(selectedLeaf());
  syncButtons();
}

void LeafPanel::readLeafImages() {
  images_.clear();
  if (session_dir_.isEmpty()) return;
  const std::filesystem::path dir = session_dir_.toStdString();
  auto manifest = core::readSessionManifest(dir);
  if (!manifest) return;
  for (const core::ImageRecord& r : manifest->images)  // acquisition order: the latest wins
    if (r.purpose == "diagnosis" && r.leaf_index)
      images_[*r.leaf_index] = QString::fromStdString((dir / r.file).string());
}

void LeafPanel::showLeafImage(int leaf_index) {
  const auto it = images_.find(leaf_index);
  if (it == images_.end()) {
    view_->setImage(
        {}, leaf_index > 0
                ? tr("Leaf %1 has no colour image yet: press Take color image.").arg(leaf_index)
                : tr("No leaf chosen."));
    return;
  }
  auto image = core::readImage(it->second.toStdString());
  if (!image) {
    view_->setImage(
        {},
        tr("Cannot show %1: %2").arg(it->second, QString::fromStdString(image.error().message)));
    return;
  }
  view_->setImage(toQImage(*image));
}

int LeafPanel::selectedLeaf() const {
  return leaves_->currentIndex() >= 0 ? leaves_->currentData().toInt() : 0;
}

void LeafPanel::selectLeaf(int leaf_index) {
  const int row = leaves_->findData(leaf_index);
  if (row < 0 || row == leaves_->currentIndex()) return;
  const QSignalBlocker block(leaves_);
  leaves_->setCurrentIndex(row);
  showLeafImage(leaf_index);
}

void LeafPanel::setStationState(bool arm_ready, bool busy) {
  arm_ready_ = arm_ready;
  busy_ = busy;
  syncButtons();
}

void LeafPanel::syncButtons() {
  const bool leaf = processed_ && selectedLeaf() > 0 && !busy_;
  acquire_->setEnabled(leaf);
  image_->setEnabled(leaf && arm_ready_);
  grip_->setEnabled(leaf && arm_ready_);
  diagnose_->setEnabled(processed_ && !busy_ && !images_.empty());
  leaves_->setEnabled(!busy_);
}

void LeafPanel::showOutcome(const LeafOutcome& o) {
  if (o.session_dir != session_dir_) return;
  action_->setText(o.error.isEmpty() ? o.summary : o.error);
  if (o.action == LeafAction::Image && o.error.isEmpty()) {
    readLeafImages();
    if (o.leaf_index != selectedLeaf()) selectLeaf(o.leaf_index);
    showLeafImage(o.leaf_index);
    syncButtons();
  }
  emit outcomeShown(o);
}

void LeafPanel::showDiagnosis(const core::TraitsDiagnosis& d) {
  if (d.call == "not_run" || d.call.empty()) {
    diagnosis_->setText(images_.empty()
                            ? tr("Diagnosis: not run (take a colour image of a leaf first).")
                            : tr("Diagnosis: not run (press Diagnose)."));
    return;
  }
  QStringList lines{
      tr("<b>Plant: %1</b>").arg(callText(d.call, d.infected_probability).toHtmlEscaped())};
  for (const core::TraitsLeafDiagnosis& l : d.per_leaf) {
    const QString who =
        l.leaf_index ? tr("Leaf %1").arg(*l.leaf_index) : QString::fromStdString(l.file);
    const QString basis =
        l.leaf_colour_only.value_or(false)
            ? tr(" (from the leaf's colour alone: too narrow for a texture window)")
            : QString();
    lines << (l.probability ? tr("%1: %2%3").arg(who, callText(l.call, l.probability), basis)
                            : tr("%1: not diagnosed: %2").arg(who, QString::fromStdString(l.error)))
                 .toHtmlEscaped();
  }
  diagnosis_->setText(lines.join(QStringLiteral("<br>")));
}

void LeafPanel::showNote(const QString& text) {
  action_->setText(text);
}

QString LeafPanel::actionText() const {
  return action_->text();
}

QString LeafPanel::diagnosisText() const {
  return diagnosis_->text();
}

}  // namespace phenoarm::ui
