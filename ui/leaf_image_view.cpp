// SPDX-License-Identifier: GPL-3.0-or-later
#include "ui/leaf_image_view.h"

#include <algorithm>

#include <QPainter>
#include <QPen>

namespace phenoarm::ui {

LeafImageView::LeafImageView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(160, 110);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  note_ = tr("No leaf image yet: choose a leaf and press Take color image.");
}

void LeafImageView::setImage(const QImage& image, const QString& note) {
  image_ = image;
  if (!note.isEmpty() || image.isNull()) note_ = note;
  update();
}

QRectF LeafImageView::imageRect() const {
  if (image_.isNull()) return {};
  const QSizeF fitted = QSizeF(image_.size()).scaled(QSizeF(size()), Qt::KeepAspectRatio);
  return {QPointF((width() - fitted.width()) / 2, (height() - fitted.height()) / 2), fitted};
}

void LeafImageView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  if (image_.isNull()) {
    p.setPen(palette().color(QPalette::PlaceholderText));
    p.drawText(rect().adjusted(8, 8, -8, -8), Qt::AlignCenter | Qt::TextWordWrap, note_);
    return;
  }
  const QRectF r = imageRect();
  p.setRenderHint(QPainter::SmoothPixmapTransform);
  p.drawImage(r, image_);
  // A dark outline under a bright line keeps the cross visible on pale and dark leaves.
  const QPointF c = r.center();
  const double arm = kCrosshairShare * std::min(r.width(), r.height());
  for (const auto& [colour, width] : {std::pair{QColor(0, 0, 0, 160), 3.0}, std::pair{QColor(255, 64, 64), 1.0}}) {
    p.setPen(QPen(colour, width));
    p.drawLine(QPointF(c.x() - arm, c.y()), QPointF(c.x() + arm, c.y()));
    p.drawLine(QPointF(c.x(), c.y() - arm), QPointF(c.x(), c.y() + arm));
    p.drawEllipse(c, arm / 3, arm / 3);
  }
}

}  // namespace phenoarm::ui
