// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once

#include <QImage>
#include <QString>
#include <QWidget>

namespace phenoarm::ui {

/// A leaf colour image fitted into the widget (aspect kept) with a crosshair on the image
/// centre, where the DSLR's optical axis meets the leaf: the technician sees at a glance
/// whether the leaf centre was hit. Without an image it shows a short note. GUI thread only.
class LeafImageView : public QWidget {
  Q_OBJECT

 public:
  explicit LeafImageView(QWidget* parent = nullptr);

  /// Shows `image` (a null image clears the view and shows `note`).
  void setImage(const QImage& image, const QString& note = {});
  const QImage& image() const { return image_; }
  /// Where the image is drawn inside the widget, in widget pixels (empty without an image).
  QRectF imageRect() const;

  QSize sizeHint() const override { return {360, 240}; }

  /// Crosshair arm length as a share of the drawn image's shorter side.
  static constexpr double kCrosshairShare = 0.08;

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QImage image_;
  QString note_;
};

}  // namespace phenoarm::ui
